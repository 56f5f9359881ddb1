#include "core/likelihood_gate.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::core {
namespace {

// Validates before anything is sized, so bad values give their message, not a length_error.
int CheckedWindow(int modules, const GateConfig& config) {
  config.Validate();
  if (modules < 1) throw std::invalid_argument("LikelihoodGate: modules must be >= 1, got " + std::to_string(modules));
  return config.window;
}

}  // namespace

LikelihoodGate::LikelihoodGate(int modules, const GateConfig& config)
    : window_(modules, CheckedWindow(modules, config)) {}

void LikelihoodGate::Observe(std::span<const double> p) {
  if (static_cast<int>(p.size()) != Modules()) throw std::invalid_argument("Gate::Observe: one probability per module");
  const std::span<double> slot = window_.Next();
  for (std::size_t i = 0; i < p.size(); ++i) slot[i] = std::log(p[i]);
  window_.Commit();
}

void LikelihoodGate::ObserveHeld(std::span<const double> log_p, int frames) {
  if (static_cast<int>(log_p.size()) != Modules())
    throw std::invalid_argument("Gate::ObserveHeld: one value per module");
  if (frames < 1) throw std::invalid_argument("Gate::ObserveHeld: frames must be >= 1, got " + std::to_string(frames));
  const std::span<double> slot = window_.Next();
  for (std::size_t i = 0; i < log_p.size(); ++i) slot[i] = log_p[i];
  window_.Commit();
}

}  // namespace mmrl::core
