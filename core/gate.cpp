#include "core/gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::core {

namespace {

// Validates before anything is sized, so bad values give their message, not a length_error.
const GateConfig& Checked(int modules, const GateConfig& config) {
  config.Validate();
  if (modules < 1) throw std::invalid_argument("SoftmaxProductGate: modules must be >= 1, got " + std::to_string(modules));
  return config;
}

}  // namespace

SoftmaxProductGate::SoftmaxProductGate(int modules, const GateConfig& config) : config_(Checked(modules, config)) {
  history_.assign(static_cast<std::size_t>(config_.window) * static_cast<std::size_t>(modules), 0.0);
  log_g_.assign(static_cast<std::size_t>(modules), 0.0);
}

void SoftmaxProductGate::Reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
  std::fill(log_g_.begin(), log_g_.end(), 0.0);
  filled_ = head_ = 0;
}

void SoftmaxProductGate::Observe(std::span<const double> p) {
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

void SoftmaxProductGate::NormalisedInto(std::vector<double>& g) const {
  const double top = *std::max_element(log_g_.begin(), log_g_.end());
  g.resize(log_g_.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) sum += g[i] = std::exp(log_g_[i] - top);
  for (double& v : g) v /= sum;
}

int SoftmaxProductGate::Selected() const {
  int best = 0;
  for (int i = 1; i < Modules(); ++i) {
    if (log_g_[i] > log_g_[best]) best = i;
  }
  return best;
}

}  // namespace mmrl::core
