#include "bench/experiment/sequential.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace mmrl::bench {
namespace {

double LogBeta(double a, double b) { return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b); }

}  // namespace

void PairedEProcess::Add(bool agent_success, bool baseline_success) {
  if (agent_success && !baseline_success) ++agent_wins_;
  if (baseline_success && !agent_success) ++baseline_wins_;
}

double PairedEProcess::LogE() const {
  const double n = static_cast<double>(Discordant()), s = static_cast<double>(agent_wins_);
  return n * std::numbers::ln2 + LogBeta(s + 0.5, n - s + 0.5) - LogBeta(0.5, 0.5);
}

double PairedEProcess::E() const {  // finite: capped at the largest double (log E past about 709)
  return std::min(std::exp(LogE()), std::numeric_limits<double>::max());
}

bool PairedEProcess::Decided(double alpha) const {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("PairedEProcess: alpha must be in (0, 1)");
  return LogE() >= -std::log(alpha);
}

}  // namespace mmrl::bench
