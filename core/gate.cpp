#include "core/gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mmrl::core {

Gate::Gate(int modules, const GateConfig& config)
    : config_(config), history_(static_cast<std::size_t>(config.window) * modules, 0.0), log_g_(modules, 0.0) {
  config.Validate();
  if (modules < 1) throw std::invalid_argument("Gate: modules must be >= 1");
}

void Gate::Reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
  std::fill(log_g_.begin(), log_g_.end(), 0.0);
  filled_ = head_ = 0;
}

void Gate::Observe(std::span<const double> p) {
  const int M = Modules();
  if (static_cast<int>(p.size()) != M) throw std::invalid_argument("Gate::Observe: one probability per module");
  double top = -INFINITY;
  for (double v : p) top = std::max(top, config_.lambda * v);
  double sum = 0.0;
  for (double v : p) sum += std::exp(config_.lambda * v - top);
  const double log_norm = top + std::log(sum);
  double* slot = &history_[static_cast<std::size_t>(head_) * M];
  for (int i = 0; i < M; ++i) slot[i] = config_.lambda * p[i] - log_norm;
  filled_ = std::min(filled_ + 1, config_.window);
  head_ = (head_ + 1) % config_.window;
  // Re-summed over the window each step (T x M additions) rather than updated incrementally, so
  // no rounding drift accumulates over long episodes.
  std::fill(log_g_.begin(), log_g_.end(), 0.0);
  for (int k = 0; k < filled_; ++k) {
    for (int i = 0; i < M; ++i) log_g_[i] += history_[static_cast<std::size_t>(k) * M + i];
  }
}

std::vector<double> Gate::Normalised() const {
  std::vector<double> g;
  NormalisedInto(g);
  return g;
}

void Gate::NormalisedInto(std::vector<double>& g) const {
  const double top = *std::max_element(log_g_.begin(), log_g_.end());
  g.resize(log_g_.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) sum += g[i] = std::exp(log_g_[i] - top);
  for (double& v : g) v /= sum;
}

int Gate::Selected() const {
  int best = 0;
  for (int i = 1; i < Modules(); ++i) {
    if (log_g_[i] > log_g_[best]) best = i;
  }
  return best;
}

}  // namespace mmrl::core
