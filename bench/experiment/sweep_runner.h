// Runs a sweep: many points (configs that differ in a few settings), each over the same learning
// seeds, with every stage cached by the settings it reads. Exploration is keyed by the simulator,
// exploration and seed settings; the learned system by those plus model.* and planner.*; an
// agent's evaluation by everything but the run's name, learn.seeds and eval.agents, and, for an
// agent that does not depend on the gate, also not gate.*. So a lambda x T sweep explores and
// learns once per learning seed, and evaluates one-module, the oracle, the fixed modules and
// random once per learning seed, not once per point. Trial seeds are the same at every point
// (common random numbers): every point is paired with every other and with the baselines.
//
// The unit of work is (point, learning seed, agent): its trials are written to the store as one
// block, and a resumed sweep skips the blocks the store already holds (their results are read
// back). A rank or a job-array shard can take any subset of units and get the same results.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/experiment/experiment.h"
#include "bench/experiment/stages.h"

namespace mmrl::bench {

/// One validated point of a sweep.
struct SweepPointConfig {
  int index = 0;
  std::string id;                      ///< what distinguishes it ("gate.lambda=5,gate.window=10")
  std::vector<std::string> overrides;  ///< its key=value overrides of the base config
  ExperimentConfig config;
};

/// The stages a sweep caches.
enum class Stage { kExplore, kLearn, kEvaluate };

/// Hash of the settings `stage` reads (for kEvaluate: of an agent that reads the gate when
/// `gate_dependent`, else without gate.*).
std::uint64_t StageKey(const ExperimentConfig& config, Stage stage, bool gate_dependent = true);

/// A unit of work that processes (MPI ranks, job-array shards) share out: an exploration, a
/// learned system, or an evaluation (which may serve several points: the runner's cache key).
struct UnitKey {
  Stage stage = Stage::kEvaluate;
  int learn_seed = 0;
  std::uint64_t key = 0;        ///< StageKey of its stage (an evaluation's: with its agent's gate dependence)
  std::uint64_t learn_key = 0;  ///< the learned system it belongs to (0 for an exploration)
  std::string agent;            ///< evaluations only
  bool adaptive = false;        ///< evaluations only: run with an adaptive budget
  /// A stable text naming the unit ("evaluate 3 9f0c...:multi-module:fixed").
  std::string Text() const;
};

/// A deterministic share of a sweep's units for job-array shard `index` of `count`: whole
/// learned systems (learning seed, learn key) in the order the sweep meets them, dealt out in
/// turn, so a shard's evaluations never wait for another shard. A shard explores what its
/// systems need (an exploration two shards need is explored by both).
class ShardShare {
 public:
  ShardShare(const std::vector<SweepPointConfig>& points, int index, int count);
  bool Owns(const UnitKey& unit) const;
  /// How many learned systems the sweep has, and how many are this shard's.
  int Systems() const { return static_cast<int>(owner_.size()); }
  int Owned() const;

 private:
  int index_, count_;
  std::map<std::pair<int, std::uint64_t>, int> owner_;  ///< (seed, learn key) -> shard
  std::map<std::pair<int, std::uint64_t>, std::vector<std::uint64_t>>
      learns_of_;  ///< (seed, explore key) -> learn keys
};

/// What a unit cost where it ran (for the scaling model).
struct UnitCost {
  UnitKey unit;
  int point = 0;       ///< the first point it served
  double seconds = 0;  ///< wall time of the work itself
  long trials = 0;     ///< trials run (evaluations)
};

/// A unit handed to a process by a queue (unit_queue.h): its index in PlanUnits' list, and the
/// points (positions in the points vector) whose rows it is to store (those the store lacks).
struct HandedUnit {
  int index = -1;
  std::vector<int> points;
};

/// Where a sweep writes its results as it goes, and where a resumed sweep finds them. A job-array
/// shard runs the units it Claims; processes sharing a sweep run the units handed to them.
class SweepStore {
 public:
  virtual ~SweepStore() = default;
  /// May this process run `unit` (a shard's share)? Once true for a unit, true again for it.
  virtual bool Claim(const UnitKey& /*unit*/) { return true; }
  /// Whether other processes share the sweep. Then a queue (MPI: rank 0's, unit_queue.h) hands
  /// out the units: the runner runs what NextUnit hands it, in that order, instead of walking the
  /// sweep itself, and waits (Await*) for what others were handed. NextUnit: nullopt once every
  /// unit has been handed out.
  virtual bool Shared() const { return false; }
  virtual std::optional<HandedUnit> NextUnit() { return std::nullopt; }
  /// A unit handed to another process: its result once stored. Single process: LoadRun.
  virtual std::optional<AgentRun> AwaitRun(int point, int learn_seed, const std::string& agent) {
    return LoadRun(point, learn_seed, agent);
  }
  virtual std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) {
    return LoadBlob(learn_seed, key);
  }
  /// A unit this process ran (not one it shared or read back).
  virtual void RecordUnit(const UnitCost& /*cost*/) {}
  /// The stored trials (and diagnostics) of a unit of work, if it is complete.
  virtual std::optional<AgentRun> LoadRun(int point, int learn_seed, const std::string& agent) = 0;
  /// Stores a finished unit of work (one transaction).
  virtual void SaveRun(int point, int learn_seed, const AgentRun& run, const SeedPlan& seeds) = 0;
  /// The stored learning record of (point, seed) (transitions, plans, cross log-loss; no agents).
  virtual std::optional<LearnSeedResult> LoadSeed(int point, int learn_seed) = 0;
  virtual void SaveSeed(int point, const LearnSeedResult& seed) = 0;
  /// Bytes kept for the whole sweep under `key` (the explored experience of a learning seed, so a
  /// resumed sweep need not explore again).
  virtual std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) = 0;
  virtual void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) = 0;
  /// The per-step trace of one trial of a gated agent (when the sweep records traces).
  virtual void SaveTrace(int point, int learn_seed, const std::string& agent, int trial,
                         const sim::TrialResult& traced) = 0;
};

/// What the caches saved.
struct SweepCounts {
  long explored = 0, explore_reused = 0;  ///< learning seeds explored / explorations shared by another point
  long explore_resumed = 0;               ///< explorations read back from the store
  long learned = 0, learn_reused = 0;
  long evaluated = 0, eval_reused = 0, eval_resumed = 0;  ///< units run / shared / read back from the store
  long trials_run = 0;
  long traces = 0;  ///< traced trials stored
};

/// Every point's results (figures are not traced in a sweep). When processes share the sweep,
/// each one's result holds the units it ran or read; the store holds them all.
struct SweepResult {
  std::vector<ExperimentResult> points;
  SweepCounts counts;
  double seconds = 0.0;
};

/// The store key of the experience a config explores ("experience <explore key>"; + " fitted" / " held-out").
std::string ExperienceKey(const ExperimentConfig& config);
/// An exploration read back from the bytes stored under ExperienceKey.
ExploredSeed DeserializeExplored(const std::string& fitted, const std::string& heldout, const ExperimentConfig& config);

/// Checks, before any work or any write, what RunSweep needs of its points: the same learn.seeds,
/// eval.trials and eval.adaptive.* at every point (std::invalid_argument), each within this
/// machine's resources (ParameterError).
void CheckSweepPoints(const std::vector<SweepPointConfig>& points, const RunOptions& options);

/// Runs every point (CheckSweepPoints first),
/// writing into `store` when given. Progress (points, trials/s, time left) on stderr when asked.
/// With `trace_trials` > 0 and a store, the first `trace_trials` trials of every gated agent's
/// unit are run again with their per-step trace (positions, true behaviour, module, gates) and
/// stored; the results are the same trials, so nothing else changes.
SweepResult RunSweep(const std::vector<SweepPointConfig>& points, const std::string& base_path,
                     const RunOptions& options, SweepStore* store = nullptr, int trace_trials = 0);

}  // namespace mmrl::bench
