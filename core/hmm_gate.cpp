#include "core/hmm_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::core {
namespace {

double CheckedHazard(int modules, const GateConfig& config) {
  config.Validate();
  if (modules < 1) throw std::invalid_argument("HmmGate: modules must be >= 1, got " + std::to_string(modules));
  return 1.0 / config.window;
}

}  // namespace

HmmGate::HmmGate(int modules, const GateConfig& config, const GateContext& context)
    : hazard_(CheckedHazard(modules, config)),
      prior_(NormalisedPrior(modules, context, "HmmGate")),
      b_(prior_),
      scratch_(prior_.size()),
      weights_(prior_.size()) {}

void HmmGate::Reset() { b_ = prior_; }

void HmmGate::Predict(double stay) {
  for (std::size_t i = 0; i < b_.size(); ++i) b_[i] = stay * b_[i] + (1.0 - stay) * prior_[i];
}

void HmmGate::Update(std::span<const double> w) {
  double sum = 0.0;
  for (std::size_t i = 0; i < b_.size(); ++i) sum += scratch_[i] = b_[i] * w[i];
  if (!(sum > 0.0) || !std::isfinite(sum)) return;  // no module explains it: keep the prediction
  for (std::size_t i = 0; i < b_.size(); ++i) b_[i] = scratch_[i] / sum;
}

void HmmGate::Observe(std::span<const double> p) {
  if (p.size() != b_.size()) throw std::invalid_argument("Gate::Observe: one probability per module");
  Predict(1.0 - hazard_);
  Update(p);
}

void HmmGate::ObserveHeld(std::span<const double> log_p, int frames) {
  if (log_p.size() != b_.size()) throw std::invalid_argument("Gate::ObserveHeld: one value per module");
  if (frames < 1) throw std::invalid_argument("Gate::ObserveHeld: frames must be >= 1, got " + std::to_string(frames));
  Predict(std::pow(1.0 - hazard_, frames));
  const double top = *std::max_element(log_p.begin(), log_p.end());
  if (!(top > -INFINITY)) return;  // every module calls the hold impossible: the prediction stands
  for (std::size_t i = 0; i < weights_.size(); ++i)
    weights_[i] = std::exp(log_p[i] - top);  // scaled: the product can underflow
  Update(weights_);
}

}  // namespace mmrl::core
