// The results store as a sweep's sink: each finished unit of work (point, learning seed, agent)
// goes into the SQLite store in transactions as it finishes, and a resumed sweep reads finished
// units back instead of running them. Written diagnostics first, then the trials, so a unit whose
// trials are all stored is complete.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "app/record_store.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/store/result_store.h"
#include "common/records.h"

namespace mmrl::app {

class StoreSink final : public bench::SweepStore {
 public:
  /// Records every point and its report set-up (idempotent on resume), writing into `store`.
  StoreSink(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points,
            const bench::ShardShare* shard = nullptr);
  /// Reads and writes through `records` (MPI: rank 0's store); the points' set-up is written by
  /// whoever opened the store (WritePointSetups).
  StoreSink(RecordStore& records, const std::vector<bench::SweepPointConfig>& points,
            const bench::ShardShare* shard = nullptr);

  std::optional<bench::AgentRun> LoadRun(int point, int learn_seed, const std::string& agent) override;
  void SaveRun(int point, int learn_seed, const bench::AgentRun& run, const bench::SeedPlan& seeds) override;
  std::optional<bench::LearnSeedResult> LoadSeed(int point, int learn_seed) override;
  void SaveSeed(int point, const bench::LearnSeedResult& seed) override;
  std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) override;
  void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) override;
  void SaveTrace(int point, int learn_seed, const std::string& agent, int trial,
                 const sim::TrialResult& traced) override;
  bool Claim(const bench::UnitKey& unit) override;
  std::optional<bench::HandedUnit> NextUnit() override;
  bool Shared() const override { return records_->Shared(); }
  std::optional<bench::AgentRun> AwaitRun(int point, int learn_seed, const std::string& agent) override;
  std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) override;
  void RecordUnit(const bench::UnitCost& cost) override;

 private:
  const bench::SweepPointConfig& Point(int index) const;
  int AgentIndex(int point, const std::string& agent) const;
  std::unique_ptr<LocalRecords> owned_;
  RecordStore* records_;
  const std::vector<bench::SweepPointConfig>& points_;
  const bench::ShardShare* shard_;
};

/// Records every point and its report set-up in `store` (idempotent on resume).
void WritePointSetups(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points);

/// The identity of a sweep (or of one run: `points` of size 1 and an empty sweep text) in a store.
/// How a run of mmrl opens its store: settings added since at their defaults, and retired ones
/// read as their replacements, keep a stored run resumable; `allow_revision_change` as asked.
bench::StoreOptions RunStoreOptions(bool allow_revision_change);

bench::RunIdentity SweepIdentity(const std::string& name, const std::string& base_path,
                                 const bench::ExperimentConfig& base,
                                 const std::vector<bench::SweepPointConfig>& points, const std::string& sweep_text);

}  // namespace mmrl::app
