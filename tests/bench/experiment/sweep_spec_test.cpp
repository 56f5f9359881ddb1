#include "bench/experiment/sweep_spec.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "bench/config/config_loader.h"
#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {
namespace {

using Strings = std::vector<std::string>;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The ConfigError of checking the sweep file text `yaml` over the base config text `base`.
std::string CheckError(const std::string& yaml, const std::string& base = "", const Strings& args = {}) {
  return ErrorOf([&] { CheckSweep(ParseSweep(yaml, "sweep.yaml", args), base); });
}

std::string Path(const std::string& relative) { return std::string(MMRL_SOURCE_DIR) + "/" + relative; }

TEST(SweepSpec, UnknownKeysAreRefusedWhereTheyWereWritten) {
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep:\n  gate.lamda: 5,10\n"),
            "sweep.yaml:3:3: gate.lamda: unknown key (`mmrl keys` lists every key)");
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep: {}\nfixed:\n  eval.trails: 5\n"),
            "sweep.yaml:4:3: eval.trails: unknown key (`mmrl keys` lists every key)");
  EXPECT_EQ(ErrorOf([] { CheckSweep(ParseSweepArgs("paper.yaml", {"zip(gate.lambda,gate.windw)=(1,2)"}), ""); }),
            "command line: zip(gate.lambda,gate.windw)=(1,2): gate.windw: unknown key (`mmrl keys` lists every key)");
  // A retired setting names its replacement here too.
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep:\n  synthetic.enabled: true,false\n"),
            "sweep.yaml:3:3: synthetic.enabled: a setting mmrl no longer has: `synthetic.enabled: false` is now "
            "`world: field`, `synthetic.enabled: true` is now `world: synthetic` (CHANGELOG.md)");
}

TEST(SweepSpec, ValuesOfTheWrongTypeAreRefusedAtTheirExpression) {
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep:\n  gate.lambda: 5,10\n  gate.window: 10,2.5\n"),
            "sweep.yaml:4:16: gate.window: expected an integer, got '2.5'");
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep:\n  gate.window: range(0,1,0.5)\n"),
            "sweep.yaml:3:16: gate.window: expected an integer, got '0.5'");
  EXPECT_EQ(CheckError("base: p.yaml\nsweep: {}\nfixed:\n  explore.spawn_anywhere: yes\n"),
            "sweep.yaml:4:27: explore.spawn_anywhere: expected true or false, got 'yes'");
  EXPECT_EQ(CheckError("base: p.yaml\nsweep:\n  eval.agents: [multi-module, oracle]\n"),
            "sweep.yaml:3:16: eval.agents: expected a list of names, got not a list");
}

TEST(SweepSpec, EveryPointIsValidatedAndTheFirstFailureNamed) {
  EXPECT_EQ(CheckError("base: paper.yaml\nsweep:\n  gate.lambda: 5,10\n  gate.window: range(0,20,10)\n"),
            "sweep.yaml:4:16: gate.window: expected an integer in [1, 100000], got 0 (sweep point 0: "
            "gate.lambda=5,gate.window=0)");
  EXPECT_EQ(
      CheckError("base: paper.yaml\nsweep:\n  gate.window: 5,10\n  gate.lambda: 5,-1\n"),
      "sweep.yaml:4:16: gate.lambda: expected a number > 0, got -1 (sweep point 1: gate.window=5,gate.lambda=-1)");
  // a rule across keys, broken at one point only: blamed on the expression that set the first key
  const std::string cross =
      CheckError("base: paper.yaml\nsweep:\n  eval.agents:\n    - [multi-module]\n    - [multi-module, fixed-block]\n");
  EXPECT_EQ(cross.rfind("sweep.yaml:4:5: eval.agents, opponent.behaviours: agent 'fixed-block' needs a module", 0), 0u)
      << cross;
  EXPECT_NE(cross.find("(sweep point 1: eval.agents=[multi-module, fixed-block])"), std::string::npos) << cross;
  EXPECT_EQ(ErrorOf([] { CheckSweep(ParseSweepArgs("paper.yaml", {"gate.lambda=5,0"}), ""); }),
            "command line: gate.lambda=5,0: gate.lambda: expected a number > 0, got 0 (sweep point 1: gate.lambda=0)");
  // a base value broken by a point's override is blamed on the base file's key
  const std::string base = CheckError("base: paper.yaml\nsweep:\n  field.length: 4,1\n", "spawn:\n  ball_y_max: 3.6\n");
  EXPECT_NE(base.find("(sweep point 1: field.length=1)"), std::string::npos) << base;
}

TEST(SweepSpec, ValidatePointsChecksASpecAsGiven) {
  const std::string base = "gate:\n  window: 30\n";
  EXPECT_NO_THROW(ValidatePoints(ParseSweepArgs("p.yaml", {"gate.lambda=5,10", "eval.trials=500"}), base));
  EXPECT_EQ(ErrorOf([&] {
              ValidatePoints(ParseSweepArgs("p.yaml", {"gate.lambda=5,10", "eval.trials=0"}), base);
            }),
            "command line: eval.trials=0: eval.trials: expected an integer in [1, 100000000], got 0 (sweep point 0: "
            "gate.lambda=5)");
  EXPECT_EQ(ErrorOf([&] { ValidatePoints(ParseSweepArgs("p.yaml", {"gate.lambda=5,x"}), base); }),
            "command line: gate.lambda=5,x: gate.lambda: expected a number, got 'x' (sweep point 1: gate.lambda=x)");
  EXPECT_EQ(ErrorOf([&] { ValidatePoints(ParseSweepArgs("p.yaml", {"gate.lambda=5"}), "gate:\n  windw: 3\n"); }),
            "p.yaml:2:3: gate.windw: unknown key (see configs/paper.yaml for the known ones, or `mmrl keys`)");
}

TEST(SweepSpec, ValuesAreRewrittenInTheirKeysCanonicalText) {
  const SweepSpec spec = CheckSweep(
      ParseSweep(
          "base: p.yaml\nsweep:\n  gate.lambda: 5.0,1e1\n  gate.window: 010,20\n  eval.agents: [[oracle,  random]]\n",
          "sweep.yaml", {}),
      "");
  EXPECT_EQ(spec.axes[0].values, (std::vector<Strings>{{"5"}, {"10"}}));
  EXPECT_EQ(spec.axes[1].values, (std::vector<Strings>{{"10"}, {"20"}}));  // 010 is ten, not octal eight
  EXPECT_EQ(spec.axes[2].values, (std::vector<Strings>{{"[oracle, random]"}}));
  EXPECT_EQ(Expand(spec)[0].id, "gate.lambda=5,gate.window=10,eval.agents=[oracle, random]");
  EXPECT_EQ(CheckError("base: p.yaml\nsweep:\n  gate.lambda: 5,5.0\n"),
            "sweep.yaml:3:16: gate.lambda: value '5' appears twice (two points would be the same)");
}

TEST(SweepSpec, LearningSeedsAreASettingOfEveryPoint) {
  EXPECT_EQ(
      CheckError("base: p.yaml\nsweep:\n  learn.seeds: 5,10\n"),
      "sweep.yaml:3:16: learn.seeds: the learning seeds are a setting of every point, not an axis: give one value");
  const SweepSpec fixed = CheckSweep(ParseSweepArgs("p.yaml", {"learn.seeds=5"}), "");
  ASSERT_EQ(fixed.fixed.size(), 1u);
  EXPECT_EQ(Expand(fixed).at(0).overrides, (Strings{"learn.seeds=5"}));
}

TEST(SweepSpec, GateSweepIsSixBySixOverFiveSeedsAndFiveHundredTrials) {
  const SweepSpec spec = LoadSweep(Path("configs/sweep_gate.yaml"), {});
  EXPECT_EQ(spec.base_path, Path("configs/paper.yaml"));
  const auto points = Expand(spec);
  ASSERT_EQ(points.size(), 36u);
  EXPECT_EQ(points[0].id, "gate.lambda=5,gate.window=10");
  EXPECT_EQ(points[8].id, "gate.lambda=10,gate.window=30");
  EXPECT_EQ(points[14].id, "gate.lambda=20,gate.window=30");  // the paper's point
  EXPECT_EQ(points[35].id, "gate.lambda=160,gate.window=60");
  const ExperimentConfig c = LoadExperimentConfig(spec.base_path, points[14].overrides);
  EXPECT_EQ(c.learn.seeds, 5);
  EXPECT_EQ(c.eval.trials, 500);
  EXPECT_EQ(c.eval.agents,
            (Strings{"multi-module", "one-module", "oracle", "fixed-stop", "fixed-left", "fixed-right"}));
  EXPECT_DOUBLE_EQ(c.gate.lambda, 20.0);
  EXPECT_EQ(c.gate.window, 30);
  // command-line expressions apply after the file's
  const auto narrowed = Expand(LoadSweep(Path("configs/sweep_gate.yaml"), {"gate.window=30", "gate.lambda=10,20"}));
  ASSERT_EQ(narrowed.size(), 2u);
  EXPECT_EQ(narrowed[1].id, "gate.lambda=20");
}

TEST(SweepSpec, ExamplesFileShowsEveryFormAndLoads) {
  const SweepSpec spec = LoadSweep(Path("configs/sweep_examples.yaml"), {});
  EXPECT_EQ(spec.Size(), 864u);
  const std::string text = ReadConfigFile(Path("configs/sweep_examples.yaml"));
  for (const char* form :
       {"5,10,20", "range(", "logrange(", "sample(interval(", "loginterval(", "sample(range(", "zip(", "choice(",
        "eval.agents=[multi-module,oracle],[multi-module,one-module]", "learn.seeds=5"}) {
    EXPECT_NE(text.find(form), std::string::npos) << form;
  }
  const auto points = Expand(spec);
  for (std::size_t i = 0; i < points.size(); i += 97) {  // the points are real configs
    EXPECT_NO_THROW(LoadExperimentConfig(spec.base_path, points[i].overrides)) << points[i].id;
  }
}

TEST(SweepSpec, MissingBaseFileIsNamedAtTheBaseKey) {
  const auto dir = std::filesystem::temp_directory_path() / "mmrl_sweep_spec_test";
  std::filesystem::create_directories(dir);
  const std::string sweep = (dir / "s.yaml").string();
  std::ofstream(sweep) << "base: nope.yaml\nsweep:\n  gate.lambda: 5,10\n";
  EXPECT_EQ(ErrorOf([&] { LoadSweep(sweep, {}); }),
            sweep + ":1:7: base: " + (dir / "nope.yaml").string() + ": cannot open the config file");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(ErrorOf([] { LoadSweepArgs("/nonexistent/p.yaml", {"gate.lambda=1,2"}); }),
            "/nonexistent/p.yaml: cannot open the config file");
}

}  // namespace
}  // namespace mmrl::bench
