#include "reports/power.h"

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "reports/stats.h"

namespace mmrl::reports {
namespace {

void CheckOpenUnit(double v, const char* name) {
  if (!(v > 0.0 && v < 1.0))
    throw std::invalid_argument(std::string(name) + " must be in (0, 1), got " + std::to_string(v));
}

// z_a and z_b of the sample-size formulas, after checking every input.
struct Quantiles {
  double a, b;
};
Quantiles Check(double p1, double p2, const PowerOptions& o) {
  CheckOpenUnit(p1, "p1");
  CheckOpenUnit(p2, "p2");
  CheckOpenUnit(o.power, "power");
  CheckOpenUnit(o.alpha, "alpha");
  if (p1 == p2) throw std::invalid_argument("p1 and p2 must differ (no trial count detects a zero difference)");
  const boost::math::normal_distribution<double> z;
  return {boost::math::quantile(boost::math::complement(z, o.two_sided ? o.alpha / 2 : o.alpha)),
          boost::math::quantile(z, o.power)};
}

}  // namespace

TwoArmSize TrialsPerArm(double p1, double p2, const PowerOptions& options) {
  const Quantiles z = Check(p1, p2, options);
  const double q1 = 1 - p1, q2 = 1 - p2, d = std::fabs(p1 - p2);
  const double root = z.a * std::sqrt((p1 + p2) * (q1 + q2) / 2) + z.b * std::sqrt(p1 * q1 + p2 * q2);
  TwoArmSize out;
  out.normal = root * root / (d * d);
  const double r = 1 + std::sqrt(1 + 4 / (out.normal * d));
  out.corrected = out.normal / 4 * r * r;
  return out;
}

double PairsForMcNemar(double p1, double p2, double discordant, const PowerOptions& options) {
  const Quantiles z = Check(p1, p2, options);
  const double d = p1 - p2, psi = discordant;
  const double most = std::min(p1 + p2, 2 - p1 - p2);  // p11 >= 0 and p00 >= 0
  if (!(psi >= std::fabs(d) && psi <= most)) {
    throw std::invalid_argument("discordant share must be in [|p1 - p2|, min(p1 + p2, 2 - p1 - p2)] = [" +
                                std::to_string(std::fabs(d)) + ", " + std::to_string(most) + "], got " +
                                std::to_string(psi));
  }
  const double root = z.a * std::sqrt(psi) + z.b * std::sqrt(std::max(0.0, psi - d * d));
  return root * root / (d * d);
}

double McNemarExactPower(long n, double p10, double p01, double alpha) {
  if (n < 1) throw std::invalid_argument("McNemarExactPower: n must be >= 1");
  if (!(p10 >= 0 && p01 >= 0 && p10 + p01 <= 1))
    throw std::invalid_argument("McNemarExactPower: need p10, p01 >= 0, p10 + p01 <= 1");
  const double psi = p10 + p01;
  if (psi == 0.0) return 0.0;  // no discordant pairs: McNemar never rejects
  const boost::math::binomial_distribution<double> discordant(static_cast<double>(n), psi);
  double power = 0.0;
  long lo = -1;  // given d discordant pairs the test rejects b <= lo or b >= d - lo; lo grows with d
  for (long d = 1; d <= n; ++d) {
    while (lo + 1 < d - lo - 1 && McNemarExact({0, lo + 1, d - lo - 1, 0}) <= alpha) ++lo;
    if (lo < 0) continue;
    // b ~ Bin(d, p10 / psi) given d.
    const boost::math::binomial_distribution<double> split(static_cast<double>(d), p10 / psi);
    const double reject = boost::math::cdf(split, static_cast<double>(lo)) +
                          boost::math::cdf(boost::math::complement(split, static_cast<double>(d - lo - 1)));
    power += boost::math::pdf(discordant, static_cast<double>(d)) * reject;
  }
  return std::min(1.0, power);
}

long PairsForExactMcNemar(double p1, double p2, double discordant, const PowerOptions& options) {
  if (!options.two_sided) throw std::invalid_argument("PairsForExactMcNemar: the exact McNemar test here is two-sided");
  const double approx = PairsForMcNemar(p1, p2, discordant, options);
  const double d = p1 - p2, p10 = (discordant + d) / 2, p01 = (discordant - d) / 2;
  const long last = static_cast<long>(4 * approx) + 100;
  for (long n = std::max(1L, static_cast<long>(approx)); n <= last; ++n) {
    if (McNemarExactPower(n, p10, p01, options.alpha) >= options.power) return n;
  }
  return -1;
}

}  // namespace mmrl::reports
