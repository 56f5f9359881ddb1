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
  if (modules < 1)
    throw std::invalid_argument("SoftmaxProductGate: modules must be >= 1, got " + std::to_string(modules));
  return config;
}

}  // namespace

GateContext GateContext::UniformDraws(const ModuleMap& map, int switch_steps) {
  GateContext c;
  c.switch_steps = switch_steps;
  c.prior.assign(static_cast<std::size_t>(map.Modules()), 0.0);
  for (int m : map.OfBehaviour()) c.prior[static_cast<std::size_t>(m)] += 1.0 / map.Behaviours();
  return c;
}

std::vector<double> NormalisedPrior(int modules, const GateContext& context, const char* who) {
  std::vector<double> prior = context.prior;
  if (prior.empty()) prior.assign(static_cast<std::size_t>(modules), 1.0);
  if (static_cast<int>(prior.size()) != modules) {
    throw std::invalid_argument(std::string(who) + ": prior has " + std::to_string(prior.size()) + " weights for " +
                                std::to_string(modules) + " modules");
  }
  double total = 0.0;
  bool valid = true;
  for (double w : prior) {
    valid = valid && std::isfinite(w) && w >= 0.0;
    total += w;
  }
  if (!valid || !(total > 0.0))
    throw std::invalid_argument(std::string(who) + ": prior weights must be >= 0 with a positive sum");
  for (double& w : prior) w /= total;
  return prior;
}

void Gate::ObserveHeld(std::span<const double> log_p, int frames) {
  if (frames < 1) throw std::invalid_argument("Gate::ObserveHeld: frames must be >= 1, got " + std::to_string(frames));
  thread_local std::vector<double> p;  // one buffer per thread: a gate serves one trial at a time
  p.resize(log_p.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::exp(log_p[i]);
  Observe(p);
}

SoftmaxProductGate::SoftmaxProductGate(int modules, const GateConfig& config)
    : config_(Checked(modules, config)), window_(modules, config_.window) {}

void SoftmaxProductGate::Reset() { window_.Reset(); }

void SoftmaxProductGate::Observe(std::span<const double> p) {
  const int M = Modules();
  if (static_cast<int>(p.size()) != M) throw std::invalid_argument("Gate::Observe: one probability per module");
  double top = -INFINITY;
  for (double v : p) top = std::max(top, config_.lambda * v);
  double sum = 0.0;
  for (double v : p) sum += std::exp(config_.lambda * v - top);
  const double log_norm = top + std::log(sum);
  const std::span<double> slot = window_.Next();
  for (int i = 0; i < M; ++i) slot[i] = config_.lambda * p[i] - log_norm;
  window_.Commit();
}

void SoftmaxProductGate::NormalisedInto(std::vector<double>& g) const { SoftmaxOfLogsInto(window_.Sums(), g); }

int SoftmaxProductGate::Selected() const { return ArgMaxFirst(window_.Sums()); }

}  // namespace mmrl::core
