#include "core/experience.h"

#include <numeric>
#include <stdexcept>
#include <string>

namespace mmrl::core {

void ModelConfig::Validate() const {
  if (!(prior > 0.0)) throw std::invalid_argument("model.prior: expected a number > 0, got " + std::to_string(prior));
}

void GateConfig::Validate() const {
  if (!(lambda > 0.0)) throw std::invalid_argument("gate.lambda: expected a number > 0, got " + std::to_string(lambda));
  if (window < 1) throw std::invalid_argument("gate.window: expected an integer >= 1, got " + std::to_string(window));
}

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

Experience::Experience(const CellLayout& cells, int actions, int modules, const ModelConfig& model)
    : cells_(cells), model_(model), ball_(cells.Count(), actions),
      opponent_(static_cast<std::size_t>(modules), TransitionCounts(cells.Count(), actions)),
      reward_sum_(static_cast<std::size_t>(cells.Count()) * cells.Count(), 0.0),
      reward_count_(reward_sum_.size(), 0) {
  if (modules < 1) throw std::invalid_argument("Experience: modules must be >= 1");
}

double Experience::RewardOf(const Observation& to) const {
  if (to.opp_cell == cells_.Terminal()) return model_.reward_collision;
  if (to.ball_cell == cells_.Terminal()) return model_.reward_catch;
  return model_.reward_step;
}

void Experience::Add(const Observation& from, int action, const Observation& to) {
  ball_.Add(from.ball_cell, action, to.ball_cell);
  opponent_.at(static_cast<std::size_t>(from.true_behaviour)).Add(from.opp_cell, action, to.opp_cell);
  const int s1 = JointState(to.ball_cell, to.opp_cell, cells_.Count());
  reward_sum_[s1] += RewardOf(to);
  ++reward_count_[s1];
}

void Experience::Merge(const Experience& other) {
  if (other.Modules() != Modules()) throw std::invalid_argument("Experience: module count mismatch");
  ball_.Merge(other.ball_);
  for (int m = 0; m < Modules(); ++m) opponent_[m].Merge(other.opponent_[m]);
  for (std::size_t i = 0; i < reward_sum_.size(); ++i) {
    reward_sum_[i] += other.reward_sum_[i];
    reward_count_[i] += other.reward_count_[i];
  }
}

TransitionCounts Experience::PooledOpponent() const {
  TransitionCounts pooled(cells_.Count(), ball_.Actions());
  for (const auto& m : opponent_) pooled.Merge(m);
  return pooled;
}

}  // namespace mmrl::core
