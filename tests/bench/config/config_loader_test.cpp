#include "bench/config/config_loader.h"
#include "bench/experiment/experiment_config.h"

#include <gtest/gtest.h>

#include "bench/config/config_error.h"

namespace mmrl::bench {
namespace {

// The message of the ConfigError `yaml` raises (empty when it loads).
std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    ParseExperimentConfig(yaml, "x.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoader, ReadsNestedKeys) {
  const ExperimentConfig c = ParseExperimentConfig(R"(
seed: 12
field:
  width: 2.5
opponent:
  behaviours: [stop, left]
camera:
  ring_edges: [0.5, 0.8]
)",
                                                   "x.yaml");
  EXPECT_EQ(c.seed, 12u);
  EXPECT_DOUBLE_EQ(c.spec.field.width, 2.5);
  EXPECT_EQ(c.spec.opponent.behaviours.size(), 2u);
  EXPECT_EQ(c.spec.camera.Layout().rings, 2);
}

TEST(ConfigLoader, NegativeSizeNamesKeyAndLine) {
  const std::string e = ErrorOf("seed: 1\nfield:\n  width: -3\n");
  EXPECT_EQ(e, "x.yaml:3:3: field.width: expected a number in [0.2, 100], got -3");
}

TEST(ConfigLoader, ZeroPeriodIsRefused) {
  const std::string e = ErrorOf("opponent:\n  switch_period: 0\n");
  EXPECT_NE(e.find("x.yaml:2:3: opponent.switch_period: expected a number > 0"), std::string::npos) << e;
}

TEST(ConfigLoader, UnknownKeyIsAnError) {
  const std::string e = ErrorOf("field:\n  widht: 3\n");
  EXPECT_NE(e.find("x.yaml:2:3: field.widht: unknown key"), std::string::npos) << e;
}

// A setting mmrl no longer has is refused where it is written, with what replaced it; the
// replacement loads.
TEST(ConfigLoader, ARetiredSettingNamesItsReplacement) {
  const std::string e = ErrorOf("seed: 1\nsynthetic:\n  enabled: true\n");
  EXPECT_NE(e.find("x.yaml:3:3: synthetic.enabled: a setting mmrl no longer has: "), std::string::npos) << e;
  EXPECT_NE(e.find("`synthetic.enabled: true` is now `world: synthetic`"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("", {"synthetic.enabled=false"}).find("`synthetic.enabled: false` is now `world: field`"),
            std::string::npos);
  const ExperimentConfig c = ParseExperimentConfig(
      "world: synthetic\ncamera:\n  sectors: 3\n  heading_sectors: 1\n"
      "robot:\n  wheel_levels: [-1, 0, 1]\n",
      "x.yaml");
  EXPECT_EQ(c.spec.world, "synthetic");
  EXPECT_NE(ErrorOf("world: moon\n").find("x.yaml:1:1: world: unknown world 'moon', expected one of field, synthetic"),
            std::string::npos)
      << ErrorOf("world: moon\n");
}

TEST(ConfigLoader, WrongTypesAreRefused) {
  EXPECT_NE(ErrorOf("field:\n  width: abc\n").find("field.width: expected a number, got 'abc'"), std::string::npos);
  EXPECT_NE(ErrorOf("episode:\n  substeps: 2.5\n").find("episode.substeps: expected an integer, got '2.5'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("episode:\n  max_steps: 010x\n").find("episode.max_steps"), std::string::npos);
  EXPECT_NE(ErrorOf("seed: -1\n").find("seed: expected an integer >= 0"), std::string::npos);
  EXPECT_NE(ErrorOf("camera:\n  ring_edges: 0.5\n").find("camera.ring_edges: expected a list of numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf("field: 3\n").find("x.yaml:1:1: field: a section, expected its keys below it"), std::string::npos)
      << ErrorOf("field: 3\n");
}

// Inputs a careless or hostile hand gives: each refused naming file, line and what was expected,
// before it costs anything (an alias bomb expands to billions of values; refused at the cap).
TEST(ConfigLoader, HostileAndCarelessYamlIsRefusedNamingTheLine) {
  // Twice the same key, and a dotted key beside the same key in a nested map.
  EXPECT_EQ(ErrorOf("seed: 1\nfield:\n  width: 3\nseed: 2\n"),
            "x.yaml:4:1: seed: set twice in this file (first at line 1); remove one of them");
  EXPECT_EQ(ErrorOf("gate:\n  lambda: 5\ngate.lambda: 6\n"),
            "x.yaml:3:1: gate.lambda: set twice in this file (first at line 2); remove one of them");
  // A directive, a start marker and an end marker around one document are one document.
  EXPECT_EQ(ErrorOf("%YAML 1.2\n---\nseed: 1\n...\n"), "");
  EXPECT_NE(ErrorOf("seed: 1\n...\nseed: 2\n").find("x.yaml:3:1: a second YAML document"), std::string::npos);
  // Overrides still replace what the file says: that is what they are for.
  EXPECT_EQ(ErrorOf("seed: 1\n", {"seed=2"}), "");
  // A second document, an unknown tag, an alias bomb, deep nesting.
  EXPECT_NE(ErrorOf("seed: 1\n---\nseed: 2\n").find("x.yaml:2:1: a second YAML document"), std::string::npos)
      << ErrorOf("seed: 1\n---\nseed: 2\n");
  EXPECT_NE(ErrorOf("seed: !!python/object:os.system 1\n").find("unknown YAML tag"), std::string::npos)
      << ErrorOf("seed: !!python/object:os.system 1\n");
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  EXPECT_NE(ErrorOf(bomb).find("expands to more than 100000 values"), std::string::npos) << ErrorOf(bomb);
  EXPECT_NE(ErrorOf(std::string(100, '[') + std::string(100, ']')).find("nested more than 64 levels deep"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string((1 << 20) + 1, '#')).find("bytes; a YAML file mmrl reads is at most 1048576"),
            std::string::npos);
  // A section left empty (every key under it commented out) is its defaults; given a value, it says so.
  EXPECT_EQ(ErrorOf("gate:\n#  lambda: 5\nseed: 3\n"), "");
  // A sweep file given to run, control characters echoed as escapes.
  EXPECT_NE(ErrorOf("base: paper.yaml\nsweep: {}\n")
                .find("a sweep file (it has base: and sweep:), not a config: run it with "
                      "`mmrl sweep x.yaml`"),
            std::string::npos);
  const std::string control = ErrorOf("fie\x1b[31mld: 3\n");
  EXPECT_EQ(control.find('\x1b'), std::string::npos) << control;
  EXPECT_NE(control.find("fie\\x1b[31mld: unknown key"), std::string::npos) << control;
}

TEST(ConfigLoader, UnknownBehaviourIsRefused) {
  const std::string e = ErrorOf("opponent:\n  behaviours: [stop, dance]\n");
  EXPECT_NE(e.find("x.yaml:2:3: opponent.behaviours: unknown behaviour 'dance'"), std::string::npos) << e;
}

TEST(ConfigLoader, SyntaxErrorNamesTheLine) {
  const std::string e = ErrorOf("field:\n  width: [1, 2\n");
  EXPECT_EQ(e.rfind("x.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(ConfigLoader, DefaultsBrokenByAnotherKeyAreBlamedOnTheDefault) {
  const std::string e = ErrorOf("field:\n  length: 1.0\n");  // the spawn bands no longer fit
  EXPECT_NE(e.find("spawn."), std::string::npos) << e;
  EXPECT_NE(e.find("(default value)"), std::string::npos) << e;
}

TEST(ConfigLoader, OverridesApplyAfterTheFileAndAreChecked) {
  const ExperimentConfig c = ParseExperimentConfig("seed: 1\n", "x.yaml", {"opponent.speed=0.7", "seed=3"});
  EXPECT_DOUBLE_EQ(c.spec.opponent.speed, 0.7);
  EXPECT_EQ(c.seed, 3u);
  EXPECT_NE(ErrorOf("", {"opponent.sped=1"}).find("command line: opponent.sped: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"opponent.speed=-1"}).find("opponent.speed: expected a number in (0, 100]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("", {"noequals"}).find("expected key=value"), std::string::npos);
}

TEST(ConfigLoader, EmptyFileGivesTheDefaults) {
  const ExperimentConfig c = ParseExperimentConfig("", "x.yaml");
  EXPECT_EQ(c.spec.camera.sectors, sim::CameraConfig{}.sectors);
}

TEST(ConfigLoader, MissingFileIsAClearError) {
  try {
    LoadExperimentConfig("/nonexistent/cfg.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cfg.yaml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace mmrl::bench

namespace mmrl::bench {
namespace {

TEST(ConfigLoader, LearningSettingsAreCheckedToo) {
  EXPECT_NE(ErrorOf("gate:\n  lambda: -2\n").find("x.yaml:2:3: gate.lambda: expected a number > 0"), std::string::npos);
  EXPECT_NE(ErrorOf("gate:\n  window: 0\n").find("gate.window: expected an integer in [1, 100000]"), std::string::npos);
  EXPECT_NE(ErrorOf("planner:\n  discount: 1.0\n").find("x.yaml:2:3: planner.discount: expected a number in [0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("model:\n  prior: 0\n").find("model.prior"), std::string::npos);
  EXPECT_NE(ErrorOf("eval:\n  agents: [multi-module, greedy]\n").find("eval.agents: unknown agent 'greedy'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("explore:\n  spawn_anywhere: yes\n").find("explore.spawn_anywhere: expected true or false"),
            std::string::npos);
}

TEST(ConfigSchema, DumpCoversEverySettingCanonically) {
  ExperimentConfig a = ParseExperimentConfig("gate:\n  lambda: 20\n", "x.yaml");
  ExperimentConfig b = ParseExperimentConfig("gate:\n  lambda: 20.0\n", "x.yaml");
  ExperimentConfig c = ParseExperimentConfig("gate:\n  lambda: 21\n", "x.yaml");
  const std::string da = CanonicalDump(a);
  EXPECT_EQ(da, CanonicalDump(b));
  EXPECT_NE(da, CanonicalDump(c));
  EXPECT_NE(da.find("gate.lambda: 20\n"), std::string::npos);
  EXPECT_NE(da.find("opponent.behaviours: [stop, left, right]\n"), std::string::npos);
}

}  // namespace
}  // namespace mmrl::bench

#include <chrono>
#include <filesystem>
#include <fstream>

#include "bench/experiment/resources.h"

namespace mmrl::bench {
namespace {

// Defect 1: the name becomes a folder name; quotes, ';' and '/' are refused before anything runs.
TEST(ConfigLoader, RunNameIsASafeFileName) {
  const std::string e = ErrorOf("name: \"x'; touch /tmp/pwned; '\"\n");
  EXPECT_NE(e.find("x.yaml:1:1: name: expected a name of letters, digits"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("name: ../up\n").find("name: expected a name"), std::string::npos);
  EXPECT_NE(ErrorOf("name: .hidden\n").find("name: expected a name"), std::string::npos);
  EXPECT_EQ(ErrorOf("name: paper-v2_run.3\n"), "");
}

// Defect 2: every entry is checked for duplicates, not only the first.
TEST(ConfigLoader, DuplicateAgentsAnywhereAreRefused) {
  const std::string e = ErrorOf("eval:\n  agents: [oracle, random, random]\n");
  EXPECT_NE(e.find("x.yaml:2:3: eval.agents: 'random' is listed twice"), std::string::npos) << e;
}

// Defect 3: a behaviour listed twice would give two identical modules.
TEST(ConfigLoader, DuplicateBehavioursAreRefused) {
  const std::string e = ErrorOf("opponent:\n  behaviours: [stop, left, stop]\n");
  EXPECT_NE(e.find("x.yaml:2:3: opponent.behaviours: 'stop' is listed twice"), std::string::npos) << e;
}

// Defect 4: start bands that cannot hold the bodies are refused up front (they used to hang).
TEST(ConfigLoader, InfeasibleSpawnIsRefusedQuickly) {
  const auto start = std::chrono::steady_clock::now();
  const std::string e = ErrorOf(R"(field:
  width: 0.75
spawn:
  robot_y_min: 0.3
  robot_y_max: 0.3
  opponent_y_min: 0.32
  opponent_y_max: 0.32
)");
  EXPECT_NE(e.find("x.yaml:4:3: spawn.robot_y_min"), std::string::npos) << e;
  EXPECT_NE(e.find("can never start"), std::string::npos) << e;
  const std::string tight = ErrorOf("field:\n  width: 0.75\nspawn:\n  opponent_y_min: 0.2\n  opponent_y_max: 0.3\n");
  EXPECT_NE(tight.find("x.yaml:4:3: spawn.opponent_y_min"), std::string::npos) << tight;
  EXPECT_NE(tight.find("leaves no room"), std::string::npos) << tight;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

// Defect 5: a model that cannot fit in memory is refused with the figure and the setting.
TEST(Resources, ModelTooLargeForTheMachineIsRefusedUpFront) {
  const ExperimentConfig big = ParseExperimentConfig("", "x.yaml", {"camera.sectors=40", "planner.form=explicit"});
  try {
    CheckResources(big, Machine{64'000'000'000ULL, 2}, 2);
    FAIL() << "a 74 GB-per-module model fitted in 64 GB";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.Parameters().front(), "camera.sectors");
    EXPECT_NE(std::string(e.what()).find("GB per module"), std::string::npos) << e.what();
  }
  ExperimentConfig factored_big = big;
  factored_big.planner.form = "factored";
  EXPECT_NO_THROW(CheckResources(factored_big, Machine{64'000'000'000ULL, 2}, 2)) << "the factored form fits";
  ExperimentConfig paper;
  paper.planner.form = "explicit";
  EXPECT_NO_THROW(CheckResources(paper, Machine{64'000'000'000ULL, 2}, 2));
  EXPECT_THROW(CheckResources(paper, Machine{200'000'000ULL, 2}, 2), ParameterError);
  // Modules planned at once follow the thread count: one thread needs about half of two.
  const StageMemory one = EstimateMemory(paper, Machine{64'000'000'000ULL, 2}, 1);
  const StageMemory two = EstimateMemory(paper, Machine{64'000'000'000ULL, 2}, 2);
  EXPECT_GT(two.plan, one.plan + one.per_module / 2);
  const StageMemory m = EstimateMemory(paper, Machine{64'000'000'000ULL, 2}, 2);
  EXPECT_EQ(m.nonzeros_per_action, 34ULL * 34 * 34 * 34);  // dense joint rows: K^2 entries per row
}

// Results are kept for every learning seed, agent and trial: a run too big for memory is refused
// before it starts, naming the settings that size it.
TEST(Resources, TooManyTrialsAreRefusedUpFront) {
  const ExperimentConfig huge = ParseExperimentConfig("", "x.yaml", {"eval.trials=100000000", "learn.seeds=100"});
  try {
    CheckResources(huge, Machine{64'000'000'000ULL, 2}, 2);
    FAIL() << "10^10 trial results fitted in 64 GB";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.Parameters().front(), "eval.trials");
    EXPECT_NE(std::string(e.what()).find("keeping every trial's result"), std::string::npos) << e.what();
  }
  const ExperimentConfig fine = ParseExperimentConfig("", "x.yaml", {"learn.seeds=10"});
  EXPECT_NO_THROW(CheckResources(fine, Machine{64'000'000'000ULL, 2}, 2));
  const StageMemory a = EstimateMemory(fine, Machine{}, 2);
  const ExperimentConfig twice = ParseExperimentConfig("", "x.yaml", {"learn.seeds=20"});
  EXPECT_GT(EstimateMemory(twice, Machine{}, 2).evaluate, a.evaluate * 3 / 2) << "grows with the seeds";
}

// Defect 6: a directory is not a config file.
TEST(ConfigLoader, DirectoryIsNotAConfig) {
  try {
    LoadExperimentConfig(MMRL_SOURCE_DIR "/configs");
    FAIL() << "a directory was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(ConfigCheck, EverySettingSaysWhereItCameFrom) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "mmrl_sources_test.yaml";
  std::ofstream(file) << "seed: 4\ngate:\n  lambda: 7\n";
  const auto sources = SettingSources(file.string(), {"gate.window=9"});
  std::map<std::string, SettingSource> by_key;
  for (const auto& s : sources) by_key[s.key] = s;
  EXPECT_EQ(by_key.at("gate.lambda").source, file.string() + ":3:3");
  EXPECT_EQ(by_key.at("gate.lambda").value, "7");
  EXPECT_EQ(by_key.at("gate.window").source, "command line");
  EXPECT_EQ(by_key.at("opponent.speed").source, "default");
  std::filesystem::remove(file);
}

// configs/paper.yaml is the documented reference: it sets every key there is.
TEST(ConfigCheck, PaperConfigDocumentsEveryKey) {
  for (const auto& s : SettingSources(MMRL_SOURCE_DIR "/configs/paper.yaml", {})) {
    EXPECT_NE(s.source, "default") << s.key << " is missing from configs/paper.yaml";
  }
  ExperimentConfig defaults;
  for (const auto& d : BuildSchema(defaults).Docs()) {
    EXPECT_FALSE(d.type.empty()) << d.key;
    if (d.key.find("_y_max") == std::string::npos) EXPECT_FALSE(d.doc.empty()) << d.key << " has no description";
  }
}

// configs/persistent.yaml is the paper config with one behaviour per trial (and per exploration
// episode): only the name and the switch period differ.
TEST(ConfigCheck, PersistentConfigIsThePaperConfigWithoutSwitches) {
  const ExperimentConfig persistent = LoadExperimentConfig(MMRL_SOURCE_DIR "/configs/persistent.yaml");
  ExperimentConfig paper = LoadExperimentConfig(MMRL_SOURCE_DIR "/configs/paper.yaml");
  EXPECT_EQ(persistent.name, "persistent");
  EXPECT_GT(persistent.spec.SwitchSteps(), persistent.spec.episode.max_steps);
  EXPECT_GT(persistent.spec.SwitchSteps(), persistent.explore.max_steps);
  paper.name = persistent.name;
  paper.spec.opponent.switch_period = persistent.spec.opponent.switch_period;
  EXPECT_EQ(CanonicalDump(paper), CanonicalDump(persistent));
}

TEST(ConfigLoader, ErrorsFromLowerLayersAreMappedToTheirKeys) {
  // The planner validates its own "discount"; the config layer places it at planner.discount.
  EXPECT_NE(ErrorOf("planner:\n  discount: 1.5\n").find("x.yaml:2:3: planner.discount: expected a number in [0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("gate:\n  kind: vote\n").find("gate.kind: unknown gate 'vote'"), std::string::npos);
}

TEST(ConfigLoader, GateKindActAndSignalAreCheckedByName) {
  EXPECT_NE(
      ErrorOf("gate:\n  lambda: 3\n  kind: filtre\n")
          .find("x.yaml:3:3: gate.kind: unknown gate 'filtre', expected one of softmax-product, likelihood, filter"),
      std::string::npos)
      << ErrorOf("gate:\n  lambda: 3\n  kind: filtre\n");
  EXPECT_NE(ErrorOf("gate:\n  act: greedy\n")
                .find("x.yaml:2:3: gate.act: unknown acting rule 'greedy', expected one of select, qmdp"),
            std::string::npos)
      << ErrorOf("gate:\n  act: greedy\n");
  EXPECT_NE(ErrorOf("gate:\n  signal: ball\n")
                .find("x.yaml:2:3: gate.signal: unknown gate signal 'ball', expected one of opponent, joint"),
            std::string::npos)
      << ErrorOf("gate:\n  signal: ball\n");
  const ExperimentConfig c = ParseExperimentConfig("gate:\n  kind: filter\n  act: qmdp\n  signal: joint\n", "x.yaml");
  EXPECT_EQ(c.gate.kind, "filter");
  EXPECT_EQ(c.gate.act, "qmdp");
  EXPECT_EQ(c.gate.signal, "joint");
  EXPECT_EQ(ExperimentConfig().gate.act, "select");
  EXPECT_EQ(ExperimentConfig().gate.signal, "opponent");
}

}  // namespace
}  // namespace mmrl::bench

#include "bench/experiment/provenance.h"

namespace mmrl::bench {
namespace {

// Defect 12: the revision is the one the binary was built from, compiled in, never read from
// the source folder at run time.
TEST(Provenance, RevisionIsCompiledIntoTheBinary) {
  const std::string rev = BuildRevision();
  ASSERT_FALSE(rev.empty());
  if (std::filesystem::exists(MMRL_SOURCE_DIR "/.git")) {
    EXPECT_NE(rev, "unknown") << "built from a git checkout, the revision must be known";
  }
  EXPECT_EQ(rev.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace mmrl::bench

#include "bench/experiment/agent_registry.h"

namespace mmrl::bench {
namespace {

// A control is one registry entry per behaviour: the config check knows it, and refuses a module
// the run will not have.
TEST(AgentRegistry, FixedModuleControlsAreKnownAndChecked) {
  EXPECT_TRUE(IsKnownAgent("fixed-stop"));
  EXPECT_TRUE(IsKnownAgent("fixed-block"));
  EXPECT_EQ(ErrorOf("eval:\n  agents: [multi-module, fixed-left]\n"), "");
  const std::string e = ErrorOf("eval:\n  agents: [multi-module, fixed-block]\n");
  EXPECT_NE(e.find("x.yaml:2:3: eval.agents, opponent.behaviours: agent 'fixed-block' needs a module 'block'"),
            std::string::npos)
      << e;
  EXPECT_THROW(MakeAgent("fixed-stop", AgentContext{nullptr, nullptr}), std::invalid_argument);
}

// The shuffled gate replays multi-module's own runs, so it cannot run without it; learning seeds
// are counted from 1.
TEST(AgentRegistry, ShuffledGateNeedsTheGatedAgentAndSeedsArePositive) {
  EXPECT_EQ(ErrorOf("eval:\n  agents: [multi-module, shuffled-gate]\n"), "");
  const std::string e = ErrorOf("eval:\n  agents: [oracle, shuffled-gate]\n");
  EXPECT_NE(e.find("x.yaml:2:3: eval.agents: agent 'shuffled-gate' replays the module runs of 'multi-module'"),
            std::string::npos)
      << e;
  const std::string s = ErrorOf("learn:\n  seeds: 0\n");
  EXPECT_NE(s.find("x.yaml:2:3: learn.seeds"), std::string::npos) << s;
  EXPECT_NE(ErrorOf("explore:\n  heldout_episodes: -1\n").find("explore.heldout_episodes"), std::string::npos);
}

// An adaptive budget needs a baseline that runs in full, before the gated agents, and a block
// no longer than the budget; each mistake is named at its key.
TEST(AdaptiveBudget, BaselineAndBlockAreChecked) {
  const std::string on = "eval:\n  trials: 200\n  agents: [multi-module, one-module]\n  adaptive:\n    enabled: true\n";
  EXPECT_EQ(ErrorOf(on), "");
  EXPECT_EQ(ErrorOf("eval:\n  agents: [multi-module]\n  adaptive:\n    baseline: oracle\n"), "")
      << "not checked while adaptive budgets are off";
  const std::string missing = ErrorOf(on + "    baseline: oracle\n");
  EXPECT_NE(
      missing.find("eval.adaptive.baseline, eval.agents: the adaptive baseline 'oracle' must be one of eval.agents"),
      std::string::npos)
      << missing;
  EXPECT_NE(missing.find("x.yaml:6:5"), std::string::npos) << "at the baseline's line: " << missing;
  const std::string gated = ErrorOf(on + "    baseline: multi-module\n");
  EXPECT_NE(gated.find("eval.adaptive.baseline: the adaptive baseline 'multi-module' depends on the gate"),
            std::string::npos)
      << gated;
  const std::string block = ErrorOf(on + "    block: 500\n");
  EXPECT_NE(block.find("eval.adaptive.block (500) must not exceed eval.trials (200)"), std::string::npos) << block;
  EXPECT_NE(ErrorOf(on + "    alpha: 1\n").find("eval.adaptive.alpha"), std::string::npos);
  EXPECT_NE(ErrorOf(on + "    alpha: 0\n").find("eval.adaptive.alpha"), std::string::npos);
  EXPECT_NE(ErrorOf(on + "    block: 0\n").find("eval.adaptive.block"), std::string::npos);
  EXPECT_NE(ErrorOf(on + "    baseline: nobody\n").find("eval.adaptive.baseline"), std::string::npos);
  EXPECT_NE(ErrorOf(on + "    stop: yes\n").find("eval.adaptive.stop"), std::string::npos) << "unknown key";
}

}  // namespace
}  // namespace mmrl::bench
