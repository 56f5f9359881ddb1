#include "bench/config/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "bench/config/sweep_expression.h"
#include "core/rng.h"

namespace mmrl::bench {
namespace {

using Strings = std::vector<std::string>;

// The message of the ConfigError `f` raises (empty when it does not throw).
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string ArgsError(const Strings& args) {
  return ErrorOf([&] { ParseSweepArgs("base.yaml", args); });
}

std::string FileError(const std::string& yaml, const Strings& args = {}) {
  return ErrorOf([&] { ParseSweep(yaml, "sweep.yaml", args); });
}

// The values of the single axis of "key=expression".
Strings ValuesOf(const std::string& expression) {
  const SweepSpec spec = ParseSweepArgs("base.yaml", {"k=" + expression});
  EXPECT_EQ(spec.axes.size(), 1u) << expression;
  Strings out;
  for (const auto& v : spec.axes.at(0).values) out.push_back(v.at(0));
  return out;
}

std::vector<double> Numbers(const Strings& s) {
  std::vector<double> out;
  for (const auto& v : s) out.push_back(std::stod(v));
  return out;
}

TEST(Sweep, ChoiceListSplitsOnlyAtTopLevelCommas) {
  EXPECT_EQ(ValuesOf("5,10,20"), (Strings{"5", "10", "20"}));
  EXPECT_EQ(ValuesOf(" 5 , 10 "), (Strings{"5", "10"}));
  EXPECT_EQ(ValuesOf("[a,b],[c]"), (Strings{"[a,b]", "[c]"}));
  EXPECT_EQ(ValuesOf("choice(a,[b,c])"), (Strings{"a", "[b,c]"}));
  EXPECT_EQ(ValuesOf("'x,y',z"), (Strings{"'x,y'", "z"}));
}

TEST(Sweep, PlainValuesAreFixedOverridesNotAxes) {
  const SweepSpec spec = ParseSweepArgs("base.yaml", {"eval.agents=[a,b]", "learn.seeds=5", "gate.lambda=20"});
  EXPECT_TRUE(spec.axes.empty());
  ASSERT_EQ(spec.fixed.size(), 3u);
  EXPECT_EQ(spec.fixed[0].value, "[a,b]");
  const auto points = Expand(spec);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].id, "base");
  EXPECT_EQ(points[0].overrides, (Strings{"eval.agents=[a,b]", "learn.seeds=5", "gate.lambda=20"}));
}

TEST(Sweep, RangeFollowsPython) {
  EXPECT_EQ(ValuesOf("range(5,65,10)"), (Strings{"5", "15", "25", "35", "45", "55"}));
  EXPECT_EQ(ValuesOf("range(0,3)"), (Strings{"0", "1", "2"}));
  EXPECT_EQ(ValuesOf("range(5,0,-2)"), (Strings{"5", "3", "1"}));
  EXPECT_EQ(ValuesOf("range(-2,2,3)"), (Strings{"-2", "1"}));
  EXPECT_EQ(ValuesOf("range(0,1,0.25)"), (Strings{"0", "0.25", "0.5", "0.75"}));
  EXPECT_EQ(ValuesOf("range(0.1,0.4,0.1)"), (Strings{"0.1", "0.2", "0.3"}));  // 0.1 + 3 * 0.1 > 0.4 is stop
  EXPECT_EQ(ValuesOf("range(1,2.5)"), (Strings{"1", "2"}));
  EXPECT_EQ(ValuesOf("range(-9000000000000000000,9000000000000000000,6000000000000000000)"),
            (Strings{"-9000000000000000000", "-3000000000000000000", "3000000000000000000"}));
  // start + i*step, not summed up: summing 0.1 a thousand times drifts past 100.00000000000001
  const Strings many = ValuesOf("range(0,100.05,0.1)");
  ASSERT_EQ(many.size(), 1001u);
  EXPECT_EQ(many[3], "0.3");
  EXPECT_EQ(many.back(), "100");
}

TEST(Sweep, LogRangeFollowsGeomspace) {
  EXPECT_EQ(ValuesOf("logrange(5,160,6)"), (Strings{"5", "10", "20", "40", "80", "160"}));
  EXPECT_EQ(ValuesOf("logrange(1,1000,4)"), (Strings{"1", "10", "100", "1000"}));
  EXPECT_EQ(ValuesOf("logrange(0.001,0.1,3)"), (Strings{"0.001", "0.01", "0.1"}));
  EXPECT_EQ(ValuesOf("logrange(100,1,3)"), (Strings{"100", "10", "1"}));
  EXPECT_EQ(ValuesOf("logrange(3,7,1)"), (Strings{"3"}));
}

TEST(Sweep, SampleDrawsFromTheSplitMix64StreamOfItsSeed) {
  for (std::uint64_t k = 0; k < 4; ++k) {  // draw k = the mixer of core/rng.h on seed + k * gamma
    EXPECT_EQ(SampleDraw(42, k), core::SplitMix64(42 + k * 0x9E3779B97F4A7C15ULL));
  }
  const Strings a = ValuesOf("sample(interval(0.5,2), n=5, seed=11)");
  EXPECT_EQ(a, ValuesOf("sample(interval(0.5,2), seed=11, n=5)"));  // deterministic, named args in any order
  EXPECT_NE(a, ValuesOf("sample(interval(0.5,2), n=5, seed=12)"));
  ASSERT_EQ(a.size(), 5u);
  const std::vector<double> v = Numbers(a);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_GE(v[i], 0.5);
    EXPECT_LT(v[i], 2.0);
    if (i) {
      EXPECT_LT(v[i - 1], v[i]) << "sorted ascending";
    }
  }
  // the first draw of seed 11, by hand: u = (draw >> 11) * 2^-53
  const double u0 = static_cast<double>(core::SplitMix64(11) >> 11) * 0x1.0p-53;
  EXPECT_NE(std::find(a.begin(), a.end(), NumberText(0.5 + 1.5 * u0)), a.end());

  for (double x : Numbers(ValuesOf("sample(loginterval(1e-6,1e-2), n=20, seed=3)"))) {
    EXPECT_GE(x, 1e-6);
    EXPECT_LT(x, 1e-2);
  }
  const Strings r = ValuesOf("sample(range(0,100,5), n=6, seed=9)");
  ASSERT_EQ(r.size(), 6u);
  const std::vector<double> rv = Numbers(r);
  for (std::size_t i = 0; i < rv.size(); ++i) {
    EXPECT_EQ(static_cast<int>(rv[i]) % 5, 0);
    if (i) {
      EXPECT_LT(rv[i - 1], rv[i]) << "distinct, in the range's order";
    }
  }
  EXPECT_EQ(ValuesOf("sample(range(1,4), n=3, seed=5)"), (Strings{"1", "2", "3"}));  // the whole range
}

TEST(Sweep, ZippedKeysVaryTogether) {
  const SweepSpec spec =
      ParseSweepArgs("base.yaml", {"zip(gate.lambda,gate.window)=(5,10),(20,30),(40,60)", "seed=1,2"});
  ASSERT_EQ(spec.axes.size(), 2u);
  EXPECT_EQ(spec.axes[0].keys, (Strings{"gate.lambda", "gate.window"}));
  const auto points = Expand(spec);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].id, "gate.lambda=5,gate.window=10,seed=1");
  EXPECT_EQ(points[3].id, "gate.lambda=20,gate.window=30,seed=2");
  EXPECT_EQ(points[3].overrides, (Strings{"gate.lambda=20", "gate.window=30", "seed=2"}));
}

TEST(Sweep, FirstAxisVariesSlowestAndIdsAreStable) {
  const Strings args = {"a.x=1,2", "b=range(0,3)", "c=[p,q]"};
  const auto points = Expand(ParseSweepArgs("base.yaml", args));
  ASSERT_EQ(points.size(), 6u);
  const Strings ids = {"a.x=1,b=0", "a.x=1,b=1", "a.x=1,b=2", "a.x=2,b=0", "a.x=2,b=1", "a.x=2,b=2"};
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].index, static_cast<int>(i));
    EXPECT_EQ(points[i].id, ids[i]);
    EXPECT_EQ(points[i].overrides.front(), "c=[p,q]");  // fixed overrides first
  }
  const auto again = Expand(ParseSweepArgs("base.yaml", args));
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(again[i].overrides, points[i].overrides);
  EXPECT_EQ(PointId(ParseSweepArgs("base.yaml", args), {1, 2}), "a.x=2,b=2");
}

const char* const kFile = R"(base: paper.yaml
sweep:
  gate.lambda: 5,10,20,40,80,160
  gate.window: range(5,65,10)
  eval.agents: [[multi-module, oracle], [one-module]]
  zip(model.prior,planner.discount): [[0.5, 0.99], [1, 0.95]]
fixed:
  learn.seeds: 5
  eval.trials: 500
  camera.ring_edges: [0.4, 0.6]
)";

TEST(SweepFile, ReadsAxesListsZipsAndFixedOverrides) {
  const SweepSpec spec = ParseSweep(kFile, "configs/sweep.yaml", {});
  EXPECT_EQ(spec.base_path, "configs/paper.yaml");  // relative to the sweep file's folder
  ASSERT_EQ(spec.axes.size(), 4u);
  EXPECT_EQ(spec.axes[1].values.size(), 6u);
  EXPECT_EQ(spec.axes[1].where.Prefix(), "configs/sweep.yaml:4:16: ");
  EXPECT_EQ(spec.axes[2].values, (std::vector<Strings>{{"[multi-module, oracle]"}, {"[one-module]"}}));
  EXPECT_EQ(spec.axes[3].values, (std::vector<Strings>{{"0.5", "0.99"}, {"1", "0.95"}}));
  EXPECT_EQ(spec.Size(), 6u * 6 * 2 * 2);
  ASSERT_EQ(spec.fixed.size(), 3u);
  EXPECT_EQ(spec.fixed[2].value, "[0.4, 0.6]");
  const auto points = Expand(spec);
  EXPECT_EQ(points[0].id,
            "gate.lambda=5,gate.window=5,eval.agents=[multi-module, oracle],model.prior=0.5,planner.discount=0.99");
  EXPECT_EQ(points[1].id,
            "gate.lambda=5,gate.window=5,eval.agents=[multi-module, oracle],model.prior=1,planner.discount=0.95");
  EXPECT_EQ(points.back().index, 143);
  EXPECT_EQ(ParseSweep("base: /abs/p.yaml\nsweep:\n  k: 1,2\n", "c/s.yaml", {}).base_path, "/abs/p.yaml");
}

TEST(SweepFile, ZipTuplesInTheFileAndPlainValuesUnderSweep) {
  const SweepSpec spec =
      ParseSweep("base: p.yaml\nsweep:\n  zip(a,b): (5,10),(20,30)\n  c: 7\n  d: [7]\n", "s.yaml", {});
  ASSERT_EQ(spec.axes.size(), 2u);  // d: [7] is an axis of one value; c: 7 a fixed override
  EXPECT_EQ(spec.axes[0].values, (std::vector<Strings>{{"5", "10"}, {"20", "30"}}));
  ASSERT_EQ(spec.fixed.size(), 1u);
  EXPECT_EQ(spec.fixed[0].key, "c");
  const SweepSpec list = ParseSweep("base: p.yaml\nsweep:\n  zip(a,b):\n    - (5,10)\n    - [20, 30]\n", "s.yaml", {});
  EXPECT_EQ(list.axes[0].values, (std::vector<Strings>{{"5", "10"}, {"20", "30"}}));
}

TEST(SweepFile, CommandLineReplacesTheFilesEntriesForTheSameKeys) {
  const SweepSpec spec = ParseSweep(kFile, "sweep.yaml", {"gate.lambda=1,2", "gate.window=30", "eval.trials=7,8"});
  ASSERT_EQ(spec.axes.size(), 4u);
  EXPECT_EQ(spec.axes[0].keys[0], "gate.lambda");  // keeps the file's position
  EXPECT_EQ(spec.axes[0].values.size(), 2u);
  EXPECT_EQ(spec.axes[0].where.Prefix(), "command line: gate.lambda=1,2: ");
  EXPECT_EQ(spec.axes[1].keys[0], "eval.agents");  // gate.window is pinned: a fixed override now
  EXPECT_EQ(spec.axes[3].keys[0], "eval.trials");  // a fixed override becomes an axis, appended
  const auto points = Expand(spec);
  EXPECT_NE(std::find(points[0].overrides.begin(), points[0].overrides.end(), "gate.window=30"),
            points[0].overrides.end());
  const SweepSpec zip = ParseSweep(kFile, "sweep.yaml", {"zip(model.prior,planner.discount)=(2,0.9)"});
  EXPECT_EQ(zip.axes[3].values, (std::vector<Strings>{{"2", "0.9"}}));
  EXPECT_EQ(FileError(kFile, {"model.prior=1,2"}),
            "command line: model.prior=1,2: model.prior: the sweep file zips it as zip(model.prior,planner.discount) "
            "(sweep.yaml:6:38): override the whole zip");
}

TEST(SweepErrors, MalformedExpressionsNameTheArgument) {
  EXPECT_EQ(
      ArgsError({"gate.window=range(5,65"}),
      "command line: gate.window=range(5,65: gate.window: unbalanced parentheses: '(' not closed in 'range(5,65'");
  EXPECT_EQ(ArgsError({"gate.window=range(5,65))"}),
            "command line: gate.window=range(5,65)): gate.window: unbalanced ')' in 'range(5,65))'");
  EXPECT_EQ(ArgsError({"gate.window=range(5,65,0)"}),
            "command line: gate.window=range(5,65,0): gate.window: range step must not be 0");
  EXPECT_EQ(ArgsError({"k=range(5)"}),
            "command line: k=range(5): k: range expects (start, stop[, step]), got 1 argument");
  EXPECT_EQ(ArgsError({"k=range(1,2,3,4)"}),
            "command line: k=range(1,2,3,4): k: range expects (start, stop[, step]), got 4 arguments");
  EXPECT_EQ(ArgsError({"k=range(5,1)"}), "command line: k=range(5,1): k: range(5,1) is empty");
  EXPECT_EQ(ArgsError({"k=range(a,3)"}), "command line: k=range(a,3): k: range: expected a number, got 'a'");
  EXPECT_EQ(ArgsError({"k=logrange(0,10,3)"}),
            "command line: k=logrange(0,10,3): k: logrange ends must be > 0, got 0 and 10");
  EXPECT_EQ(ArgsError({"k=logrange(1,-10,3)"}),
            "command line: k=logrange(1,-10,3): k: logrange ends must be > 0, got 1 and -10");
  EXPECT_EQ(ArgsError({"k=logrange(1,10,0)"}),
            "command line: k=logrange(1,10,0): k: logrange num must be an integer >= 1, got '0'");
  EXPECT_EQ(ArgsError({"k=logrange(1,10,2.5)"}),
            "command line: k=logrange(1,10,2.5): k: logrange num must be an integer >= 1, got '2.5'");
  EXPECT_EQ(ArgsError({"k=logrange(1,10)"}),
            "command line: k=logrange(1,10): k: logrange expects (start, stop, num), got 2 arguments");
}

TEST(SweepErrors, SampleNeedsNAndSeed) {
  const std::string need = "sample needs n=N and seed=S (the sample is drawn from the seed)";
  EXPECT_EQ(ArgsError({"k=sample(interval(0,1), seed=3)"}),
            "command line: k=sample(interval(0,1), seed=3): k: " + need);
  EXPECT_EQ(ArgsError({"k=sample(interval(0,1), n=3)"}), "command line: k=sample(interval(0,1), n=3): k: " + need);
  EXPECT_NE(ArgsError({"k=sample(n=3, seed=1)"}).find("k: sample needs a domain"), std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(interval(0,1), n=0, seed=1)"}).find("sample n must be an integer >= 1, got '0'"),
            std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(interval(0,1), n=2, seed=-1)"}).find("sample seed must be an integer >= 0, got '-1'"),
            std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(interval(0,1), n=2, seed=1, m=2)"}).find("sample: unknown argument 'm'"),
            std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(interval(2,1), n=2, seed=1)"}).find("interval needs lo < hi, got 2 and 1"),
            std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(loginterval(0,1), n=2, seed=1)"}).find("loginterval needs lo > 0, got 0"),
            std::string::npos);
  EXPECT_NE(ArgsError({"k=sample(range(0,3), n=4, seed=1)"}).find("sample n=4 exceeds the 3 values of range(0,3)"),
            std::string::npos);
  EXPECT_NE(
      ArgsError({"k=sample(5,6, n=1, seed=1)"}).find("sample: expected range(...), interval(lo,hi) or loginterval"),
      std::string::npos);
  EXPECT_EQ(ArgsError({"k=interval(0,1)"}),
            "command line: k=interval(0,1): k: interval(...) is a sampling domain: write sample(interval(lo,hi), n=N, "
            "seed=S)");
}

TEST(SweepErrors, ZipTuplesMustMatchTheKeys) {
  EXPECT_EQ(
      ArgsError({"zip(gate.lambda,gate.window)=(5,10),(20),(40,60)"}),
      "command line: zip(gate.lambda,gate.window)=(5,10),(20),(40,60): zip(gate.lambda,gate.window): tuple '(20)' "
      "has 1 value, expected 2 (one per zipped key)");
  EXPECT_NE(ArgsError({"zip(a,b)=5,10"}).find("zip(a,b): expected tuples of 2 values, (a1,a2),(b1,b2), got '5'"),
            std::string::npos);
  EXPECT_NE(ArgsError({"zip(a)=(5)"}).find("zip needs at least two keys"), std::string::npos);
  EXPECT_NE(ArgsError({"zip(a,a)=(5,6)"}).find("key 'a' zipped twice"), std::string::npos);
  EXPECT_NE(ArgsError({"k=(5,6)"}).find("a tuple '(5,6)' needs zipped keys"), std::string::npos);
  EXPECT_NE(FileError("base: p.yaml\nsweep:\n  zip(a,b): [[1, 2], [3]]\n")
                .find("sweep.yaml:3:22: zip(a,b): tuple of 1 values, expected 2"),
            std::string::npos);
}

TEST(SweepErrors, OtherMalformedArguments) {
  EXPECT_EQ(ArgsError({"gate.lambda"}), "command line: gate.lambda: expected key=expression");
  EXPECT_EQ(ArgsError({"=5"}), "command line: =5: expected key=expression");
  EXPECT_EQ(ArgsError({"k="}), "command line: k=: k: empty value");
  EXPECT_EQ(ArgsError({"k=5,,6"}), "command line: k=5,,6: k: empty value in '5,,6'");
  EXPECT_EQ(ArgsError({"k=rnage(1,5)"}),
            "command line: k=rnage(1,5): k: unknown sweep function 'rnage' (known: choice, range, logrange, sample "
            "(over range, interval, loginterval))");
  EXPECT_EQ(ArgsError({"k=1,range(2,4)"}),
            "command line: k=1,range(2,4): k: 'range(2,4)' inside a list of values: a list holds plain values only");
  EXPECT_EQ(ArgsError({"a b=1,2"}),
            "command line: a b=1,2: a b: malformed key 'a b' (expected dotted.key or zip(k1,k2,...))");
  EXPECT_EQ(ArgsError({"k=5,10,5"}),
            "command line: k=5,10,5: k: value '5' appears twice (two points would be the same)");
  EXPECT_EQ(ArgsError({"k=1,2", "k=3"}), "command line: k=3: k: given twice");
  EXPECT_EQ(ArgsError({"k='a,b"}), "command line: k='a,b: k: unclosed quote in ''a,b'");
  EXPECT_EQ(ArgsError({"a=range(0,1000)", "b=range(0,1000)", "c=range(0,2)"}),
            "command line: the sweep has more than 1000000 points");
}

TEST(SweepErrors, FileErrorsNameLineAndColumn) {
  EXPECT_EQ(FileError("base: paper.yaml\nsweep:\n  gate.lambda: 5,10\n  gate.window: range(5,65,0)\n"),
            "sweep.yaml:4:16: gate.window: range step must not be 0");
  EXPECT_EQ(FileError("base: paper.yaml\nsweep:\n  gate.lambda: 5,10\n  gate.lambda: 20\n"),
            "sweep.yaml:4:3: gate.lambda: given twice (first at line 3)");
  EXPECT_EQ(FileError("base: paper.yaml\nsweep:\n  gate.lambda: 5,10\nfixed:\n  gate.lambda: 20\n"),
            "sweep.yaml:5:3: gate.lambda: given twice (first at line 3)");
  EXPECT_EQ(FileError("base: paper.yaml\nsweep:\n  zip(a,b): (1,2)\n  b: 3,4\n"),
            "sweep.yaml:4:3: b: given twice (first at line 3)");
  EXPECT_EQ(FileError("base: paper.yaml\nsweeps:\n  gate.lambda: 5,10\n"),
            "sweep.yaml:2:1: sweeps: unknown key (a sweep file has base, sweep and fixed)");
  EXPECT_EQ(FileError(""), "sweep.yaml: empty sweep file: expected base:, sweep: and optionally fixed:");
  EXPECT_EQ(FileError("# nothing but a comment\n"),
            "sweep.yaml: empty sweep file: expected base:, sweep: and optionally fixed:");
  EXPECT_EQ(FileError("sweep:\n  gate.lambda: 5,10\n"),
            "sweep.yaml: base: missing: name the base config (relative to this file)");
  EXPECT_EQ(FileError("base: p.yaml\n"), "sweep.yaml: sweep: missing: the axes to vary (sweep: {} for none)");
  EXPECT_EQ(FileError("base: p.yaml\nsweep:\n"),
            "sweep.yaml:2:1: sweep: expected a map of key: expression ({} for none)");
  EXPECT_EQ(FileError("base:\nsweep: {}\n"), "sweep.yaml:1:1: base: expected the path of a config file");
  EXPECT_EQ(FileError("base: p.yaml\nbase: q.yaml\nsweep: {}\n"), "sweep.yaml:2:1: base: given twice");
  EXPECT_EQ(FileError("- base: p.yaml\n"),
            "sweep.yaml:1:1: sweep file: expected a map with base:, sweep: and optionally fixed:");
  EXPECT_EQ(FileError("base: p.yaml\nsweep:\n  gate.lambda:\n    x: 1\n"),
            "sweep.yaml:4:5: gate.lambda: expected an expression (5,10 or range(5,65,10)) or a list of values");
  EXPECT_EQ(FileError("base: p.yaml\nsweep:\n  gate.lambda:\n  gate.window: 5,10\n"),
            "sweep.yaml:3:3: gate.lambda: expected an expression (5,10 or range(5,65,10)) or a list of values");
  EXPECT_EQ(FileError("base: p.yaml\nsweep:\n  gate.lambda: []\n"),
            "sweep.yaml:3:16: gate.lambda: expected an expression (5,10 or range(5,65,10)) or a list of values");
  EXPECT_EQ(FileError("base: p.yaml\nsweep: {}\nfixed:\n  gate.lambda: 5,10\n"),
            "sweep.yaml:4:16: gate.lambda: expected one value, got a sweep expression (put it under sweep:)");
  EXPECT_EQ(FileError("base: p.yaml\nsweep: {}\nfixed:\n  learn.seeds:\n"),
            "sweep.yaml:4:3: learn.seeds: expected a value, got nothing");
  EXPECT_EQ(FileError("base: p.yaml\nsweep:\n  gate.lambda: [5, 10]\n  name: \"abc\n"),
            "sweep.yaml:4:9: name: unterminated quote");
  const std::string syntax = FileError("base: p.yaml\nsweep:\n  gate.lambda: [5, 10\n");
  EXPECT_EQ(syntax.rfind("sweep.yaml:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
}

}  // namespace
}  // namespace mmrl::bench
