#include "core/filter_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::core {
namespace {

// Checks everything before anything is sized; returns log of the normalised prior.
std::vector<double> LogPrior(int modules, const GateConfig& config, const GateContext& context) {
  config.Validate();
  if (modules < 1) throw std::invalid_argument("FilterGate: modules must be >= 1, got " + std::to_string(modules));
  if (context.switch_steps < 0) {
    throw std::invalid_argument("FilterGate: switch_steps must be >= 0, got " + std::to_string(context.switch_steps));
  }
  std::vector<double> prior = NormalisedPrior(modules, context, "FilterGate");
  for (double& w : prior) w = std::log(w);
  return prior;
}

}  // namespace

FilterGate::FilterGate(int modules, const GateConfig& config, const GateContext& context)
    : switch_steps_(context.switch_steps),
      log_prior_(LogPrior(modules, config, context)),
      log_b_(log_prior_),
      scratch_(log_prior_.size()) {}

void FilterGate::Reset() {
  log_b_ = log_prior_;
  observed_ = 0;
}

void FilterGate::Update(std::span<const double> log_p) {
  for (std::size_t i = 0; i < log_p.size(); ++i) scratch_[i] = log_b_[i] + log_p[i];
  const double top = *std::max_element(scratch_.begin(), scratch_.end());
  if (top > -INFINITY) {
    double sum = 0.0;
    for (double v : scratch_) sum += std::exp(v - top);
    const double log_norm = top + std::log(sum);
    for (std::size_t i = 0; i < log_p.size(); ++i) log_b_[i] = scratch_[i] - log_norm;
  }
}

void FilterGate::Observe(std::span<const double> p) {
  if (p.size() != log_b_.size()) throw std::invalid_argument("Gate::Observe: one probability per module");
  thread_local std::vector<double> log_p;
  log_p.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) log_p[i] = std::log(p[i]);
  Update(log_p);
  ++observed_;
  // The coming step opens a new block: a fresh, independent draw (see the header).
  if (switch_steps_ > 0 && observed_ % switch_steps_ == 0) log_b_ = log_prior_;
}

void FilterGate::ObserveHeld(std::span<const double> log_p, int frames) {
  if (log_p.size() != log_b_.size()) throw std::invalid_argument("Gate::ObserveHeld: one value per module");
  if (frames < 1) throw std::invalid_argument("Gate::ObserveHeld: frames must be >= 1, got " + std::to_string(frames));
  Update(log_p);
  const long before = observed_;
  observed_ += frames;
  if (switch_steps_ > 0 && observed_ / switch_steps_ != before / switch_steps_) log_b_ = log_prior_;
}

}  // namespace mmrl::core
