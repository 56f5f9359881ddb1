// The results store as a sweep's sink: each finished unit of work (point, learning seed, agent)
// goes into the SQLite store in transactions as it finishes, and a resumed sweep reads finished
// units back instead of running them. Written diagnostics first, then the trials, so a unit whose
// trials are all stored is complete.
#pragma once

#include <map>
#include <vector>

#include "bench/experiment/sweep_runner.h"
#include "bench/store/result_store.h"
#include "common/records.h"

namespace mmrl::app {

class StoreSink final : public bench::SweepStore {
 public:
  /// Records every point and its report set-up (idempotent on resume).
  StoreSink(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points);
  std::optional<bench::AgentRun> LoadRun(int point, int learn_seed, const std::string& agent) override;
  void SaveRun(int point, int learn_seed, const bench::AgentRun& run, const bench::SeedPlan& seeds) override;
  std::optional<bench::LearnSeedResult> LoadSeed(int point, int learn_seed) override;
  void SaveSeed(int point, const bench::LearnSeedResult& seed) override;
  std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) override;
  void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) override;
  void SaveTrace(int point, int learn_seed, const std::string& agent, int trial, const sim::TrialResult& traced) override;

 private:
  const bench::SweepPointConfig& Point(int index) const;
  bench::ResultStore& store_;
  const std::vector<bench::SweepPointConfig>& points_;
  std::map<int, reports::RunRecord> stored_;  // what each point held when first asked (before this session wrote)
};

/// The identity of a sweep (or of one run: `points` of size 1 and an empty sweep text) in a store.
bench::RunIdentity SweepIdentity(const std::string& name, const std::string& base_path,
                                 const bench::ExperimentConfig& base, const std::vector<bench::SweepPointConfig>& points,
                                 const std::string& sweep_text);

}  // namespace mmrl::app
