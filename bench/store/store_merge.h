// Joins the stores of a job array's shards (`mmrl sweep ... --shard i/N`) into one store whose
// rows are those of the same sweep run unsharded. Every check runs, reading the shards only,
// before anything is written: the shards must be one run (same name, config, sweep, base seed and
// build: the differing key is named), all N of them, each once and each finished, and no unit of
// work may be in two shards, nor an exploration with different bytes, and the target must not be
// a shard. The shards are opened read-only and never changed. Each shard is copied in one
// transaction, then recorded as merged; merging again skips recorded shards and copies nothing
// twice (rows already there are kept), so an interrupted merge can simply be rerun.
#pragma once

#include <string>
#include <vector>

namespace mmrl::bench {

struct MergeSummary {
  std::string run;  ///< the run's name
  int shards = 0;   ///< N
  int merged = 0;   ///< shards copied now (the others were merged before)
  long units = 0;   ///< (point, learning seed, agent) units in the shards
};

/// Merges `shards` into the store at `target` (created if missing). StoreError naming the file,
/// the key or the shards at fault.
MergeSummary MergeShards(const std::string& target, const std::vector<std::string>& shards);

}  // namespace mmrl::bench
