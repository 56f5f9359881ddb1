// Stored experience (section 3.1): transition counts of the ball (shared by all modules), of the
// opponent per module, and the rewards seen on entering each joint state (shared). Counts are
// integers, so merging in any order gives the same model; the one-module system pools every
// module's opponent counts into one.
#pragma once

#include <cstdint>
#include <vector>

#include "core/agent.h"
#include "core/cells.h"
#include "core/learning_config.h"

namespace mmrl::core {

/// Counts n(x, a, x') for one object, dense over cells x actions x cells.
class TransitionCounts {
 public:
  TransitionCounts(int cells, int actions);
  void Add(int x, int a, int x1, std::uint32_t n = 1) { counts_[Index(x, a, x1)] += n; }
  std::uint32_t At(int x, int a, int x1) const { return counts_[Index(x, a, x1)]; }
  /// n(x, a) = sum over x'.
  std::uint64_t RowTotal(int x, int a) const;
  std::uint64_t Total() const;
  void Merge(const TransitionCounts& other);
  int Cells() const { return cells_; }
  int Actions() const { return actions_; }

 private:
  std::size_t Index(int x, int a, int x1) const { return (static_cast<std::size_t>(x) * actions_ + a) * cells_ + x1; }
  int cells_, actions_;
  std::vector<std::uint32_t> counts_;
};

/// Everything explored, ready to be turned into models.
class Experience {
 public:
  /// `modules` opponent models (one per behaviour under the paper's fixed assignment).
  Experience(const CellLayout& cells, int actions, int modules, const ModelConfig& model);

  /// Records one transition; it goes to module `from.true_behaviour`.
  void Add(const Observation& from, int action, const Observation& to);
  /// Adds another Experience's counts (same shape).
  void Merge(const Experience& other);

  const TransitionCounts& Ball() const { return ball_; }
  const TransitionCounts& Opponent(int module) const { return opponent_[module]; }
  /// All modules' opponent counts pooled (the one-module system's experience).
  TransitionCounts PooledOpponent() const;
  int Modules() const { return static_cast<int>(opponent_.size()); }
  const CellLayout& Cells() const { return cells_; }
  /// Sum and number of rewards seen on entering joint state s' (b' * K + o').
  double RewardSum(int s1) const { return reward_sum_[s1]; }
  std::uint64_t RewardCount(int s1) const { return reward_count_[s1]; }
  std::uint64_t Transitions() const { return ball_.Total(); }
  /// The reward of a transition into `to` (catch, collision or an ordinary step).
  double RewardOf(const Observation& to) const;

 private:
  CellLayout cells_;
  ModelConfig model_;
  TransitionCounts ball_;
  std::vector<TransitionCounts> opponent_;
  std::vector<double> reward_sum_;
  std::vector<std::uint64_t> reward_count_;
};

}  // namespace mmrl::core
