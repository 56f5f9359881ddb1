#include "core/experience.h"

#include <numeric>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::core {

TransitionCounts::TransitionCounts(int cells, int actions)
    : cells_(cells), actions_(actions), counts_(static_cast<std::size_t>(cells) * actions * cells, 0) {}

std::uint64_t TransitionCounts::RowTotal(int x, int a) const {
  const auto begin = counts_.begin() + static_cast<std::ptrdiff_t>(Index(x, a, 0));
  return std::accumulate(begin, begin + cells_, std::uint64_t{0});
}

std::uint64_t TransitionCounts::Total() const { return std::accumulate(counts_.begin(), counts_.end(), std::uint64_t{0}); }

void TransitionCounts::Merge(const TransitionCounts& other) {
  if (other.cells_ != cells_ || other.actions_ != actions_) throw std::invalid_argument("TransitionCounts: shape mismatch");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

Experience::Experience(const CellLayout& cells, int actions, const ModuleMap& modules)
    : cells_(cells), map_(modules), ball_(cells.Count(), actions),
      opponent_(static_cast<std::size_t>(modules.Modules()), TransitionCounts(cells.Count(), actions)),
      entered_(static_cast<std::size_t>(cells.Count()) * static_cast<std::size_t>(cells.Count()), 0) {}

void Experience::Add(const Observation& from, int action, const Observation& to) {
  const int K = cells_.Count();
  MMRL_VALIDATE(from.ball_cell >= 0 && from.ball_cell < K && from.opp_cell >= 0 && from.opp_cell < K);
  MMRL_VALIDATE(to.ball_cell >= 0 && to.ball_cell < K && to.opp_cell >= 0 && to.opp_cell < K);
  MMRL_VALIDATE(action >= 0 && action < ball_.Actions());
  ball_.Add(from.ball_cell, action, to.ball_cell);
  opponent_[static_cast<std::size_t>(map_.ModuleOf(from.true_behaviour))].Add(from.opp_cell, action, to.opp_cell);
  ++entered_[static_cast<std::size_t>(JointState(to.ball_cell, to.opp_cell, K))];
}

void Experience::Merge(const Experience& other) {
  if (other.map_.OfBehaviour() != map_.OfBehaviour() || other.Modules() != Modules()) throw std::invalid_argument("Experience: module count mismatch");
  ball_.Merge(other.ball_);
  for (int m = 0; m < Modules(); ++m) opponent_[m].Merge(other.opponent_[m]);
  for (std::size_t i = 0; i < entered_.size(); ++i) entered_[i] += other.entered_[i];
}

TransitionCounts Experience::PooledOpponent() const {
  TransitionCounts pooled(cells_.Count(), ball_.Actions());
  for (const auto& m : opponent_) pooled.Merge(m);
  return pooled;
}

}  // namespace mmrl::core
