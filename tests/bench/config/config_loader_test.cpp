#include "bench/config/config_loader.h"

#include <gtest/gtest.h>

#include "bench/experiment/baseline_policy.h"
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
)", "x.yaml");
  EXPECT_EQ(c.seed, 12u);
  EXPECT_DOUBLE_EQ(c.spec.field.width, 2.5);
  EXPECT_EQ(c.spec.opponent.behaviours.size(), 2u);
  EXPECT_EQ(c.spec.camera.Layout().rings, 2);
}

TEST(ConfigLoader, NegativeSizeNamesKeyAndLine) {
  const std::string e = ErrorOf("seed: 1\nfield:\n  width: -3\n");
  EXPECT_EQ(e, "x.yaml:3:3: field.width: expected a number > 0, got -3");
}

TEST(ConfigLoader, ZeroPeriodIsRefused) {
  const std::string e = ErrorOf("opponent:\n  switch_period: 0\n");
  EXPECT_NE(e.find("x.yaml:2:3: opponent.switch_period: expected a number > 0"), std::string::npos) << e;
}

TEST(ConfigLoader, UnknownKeyIsAnError) {
  const std::string e = ErrorOf("field:\n  widht: 3\n");
  EXPECT_NE(e.find("x.yaml:2:3: field.widht: unknown key"), std::string::npos) << e;
}

TEST(ConfigLoader, WrongTypesAreRefused) {
  EXPECT_NE(ErrorOf("field:\n  width: abc\n").find("field.width: expected a number, got 'abc'"), std::string::npos);
  EXPECT_NE(ErrorOf("episode:\n  substeps: 2.5\n").find("episode.substeps: expected an integer, got '2.5'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("episode:\n  max_steps: 010x\n").find("episode.max_steps"), std::string::npos);
  EXPECT_NE(ErrorOf("seed: -1\n").find("seed: expected an integer >= 0"), std::string::npos);
  EXPECT_NE(ErrorOf("camera:\n  ring_edges: 0.5\n").find("camera.ring_edges: expected a list of numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf("field: 3\n").find("field: unknown key"), std::string::npos);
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
  EXPECT_NE(ErrorOf("", {"opponent.speed=-1"}).find("opponent.speed: expected a number > 0"), std::string::npos);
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

TEST(BaselinePolicy, UnknownPolicyIsRefused) {
  const sim::TrialSpec spec;
  EXPECT_NE(MakeBaselineAgent("chaser", spec), nullptr);
  try {
    MakeBaselineAgent("greedy", spec);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--policy: unknown policy 'greedy'"), std::string::npos);
  }
}

}  // namespace
}  // namespace mmrl::bench

namespace mmrl::bench {
namespace {

TEST(ConfigLoader, LearningSettingsAreCheckedToo) {
  EXPECT_NE(ErrorOf("gate:\n  lambda: -2\n").find("x.yaml:2:3: gate.lambda: expected a number > 0"), std::string::npos);
  EXPECT_NE(ErrorOf("gate:\n  window: 0\n").find("gate.window: expected an integer >= 1"), std::string::npos);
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
  const std::string da = MakeSchema(a).Dump();
  EXPECT_EQ(da, MakeSchema(b).Dump());
  EXPECT_NE(da, MakeSchema(c).Dump());
  EXPECT_NE(da.find("gate.lambda: 20\n"), std::string::npos);
  EXPECT_NE(da.find("opponent.behaviours: [stop, left, right]\n"), std::string::npos);
}

}  // namespace
}  // namespace mmrl::bench
