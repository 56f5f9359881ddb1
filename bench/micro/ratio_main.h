// Speed claims as ratios against a baseline measured in the same run: a paired benchmark runs
// the candidate and the baseline alternately inside every iteration (so a machine that changes
// speed mid-run slows both alike) and reports "ratio" = candidate rate / baseline rate. The
// main prints each paired ratio beside its design target. Never a pass/fail timing.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mmrl::micro {

/// Runs `candidate` and `baseline` alternately (order swapped each iteration); each returns the
/// items it processed. Sets counters candidate_rate, baseline_rate (items/s) and ratio.
inline void PairedRatio(benchmark::State& state, const std::function<long()>& candidate,
                        const std::function<long()>& baseline) {
  using Clock = std::chrono::steady_clock;
  double t_c = 0, t_b = 0;
  long n_c = 0, n_b = 0;
  bool candidate_first = true;
  auto time = [](const std::function<long()>& f, double& t, long& n) {
    const auto start = Clock::now();
    n += f();
    t += std::chrono::duration<double>(Clock::now() - start).count();
  };
  for (auto _ : state) {
    if (candidate_first) {
      time(candidate, t_c, n_c);
      time(baseline, t_b, n_b);
    } else {
      time(baseline, t_b, n_b);
      time(candidate, t_c, n_c);
    }
    candidate_first = !candidate_first;
  }
  const double rc = n_c / t_c, rb = n_b / t_b;
  state.counters["candidate_rate"] = rc;
  state.counters["baseline_rate"] = rb;
  state.counters["ratio"] = rc / rb;
}

/// Design target of a paired benchmark, by name.
struct Target {
  std::string benchmark;
  std::string label;
  double at_least;
};

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const auto it = r.counters.find("ratio");
      if (it == r.counters.end()) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate || !ratios_.count(name)) ratios_[name] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  /// Prints every target whose benchmark ran (the median over repetitions when repeated).
  void PrintTargets(const std::vector<Target>& targets) const {
    std::printf("\nRatios (candidate / baseline, measured alternately in the same run):\n");
    for (const auto& t : targets) {
      const auto it = ratios_.find(t.benchmark);
      if (it == ratios_.end()) continue;
      std::printf("  %-40s %6.3f   target >= %.2f: %s\n", t.label.c_str(), it->second, t.at_least,
                  it->second >= t.at_least ? "met" : "NOT met");
    }
  }

 private:
  std::map<std::string, double> ratios_;
};

/// Runs the registered benchmarks, then prints the targets.
inline int RunWithTargets(int argc, char** argv, const std::vector<Target>& targets) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintTargets(targets);
  benchmark::Shutdown();
  return 0;
}

}  // namespace mmrl::micro
