#include "reports/stats.h"

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mmrl::reports {
namespace {

double Z(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must be in (0, 1)");
  return boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + 0.5 * confidence);
}

}  // namespace

Interval Wilson(long k, long n, double confidence) {
  if (n < 1 || k < 0 || k > n) throw std::invalid_argument("Wilson: need 0 <= k <= n and n >= 1");
  const double z = Z(confidence);
  const double nd = static_cast<double>(n);
  const double p = static_cast<double>(k) / nd;
  const double z2n = z * z / nd;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / nd + z2n / (4.0 * nd));
  // At k = 0 (k = n) the bound is exactly 0 (1); the formula only reaches it up to rounding.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

Interval ClopperPearson(long k, long n, double confidence) {
  if (n < 1 || k < 0 || k > n) throw std::invalid_argument("ClopperPearson: need 0 <= k <= n and n >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must be in (0, 1)");
  const double tail = 0.5 * (1.0 - confidence);
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  using Beta = boost::math::beta_distribution<double>;
  return {k == 0 ? 0.0 : boost::math::quantile(Beta(kd, nd - kd + 1), tail),
          k == n ? 1.0 : boost::math::quantile(boost::math::complement(Beta(kd + 1, nd - kd), tail))};
}

double FisherExactTwoSided(long k1, long n1, long k2, long n2) {
  if (n1 < 1 || n2 < 1 || k1 < 0 || k2 < 0 || k1 > n1 || k2 > n2) {
    throw std::invalid_argument("FisherExactTwoSided: need 0 <= k <= n, n >= 1");
  }
  // Margins fixed: r = total successes, n = n1 (the first row), N = n1 + n2; X = successes in row 1.
  const unsigned r = static_cast<unsigned>(k1 + k2), N = static_cast<unsigned>(n1 + n2);
  const boost::math::hypergeometric_distribution<double> h(r, static_cast<unsigned>(n1), N);
  const unsigned lo = static_cast<unsigned>(std::max(0L, k1 + k2 - n2));
  const unsigned hi = static_cast<unsigned>(std::min(static_cast<long>(r), n1));
  const double observed = boost::math::pdf(h, static_cast<unsigned>(k1));
  double p = 0.0;
  for (unsigned x = lo; x <= hi; ++x) {
    const double px = boost::math::pdf(h, x);
    if (px <= observed * (1 + 1e-7)) p += px;  // relative tolerance as R's fisher.test
  }
  return std::min(1.0, p);
}

double McNemarExact(const PairedCounts& c) {
  const long d = c.a_only + c.b_only;
  if (d == 0) return 1.0;
  const boost::math::binomial_distribution<double> b(static_cast<double>(d), 0.5);
  const double tail = boost::math::cdf(b, static_cast<double>(std::min(c.a_only, c.b_only)));
  return std::min(1.0, 2.0 * tail);
}

Interval NewcombePairedDifference(const PairedCounts& c, double confidence) {
  const long N = c.N();
  if (N < 1) throw std::invalid_argument("NewcombePairedDifference: no pairs");
  const long ka = c.both + c.a_only, kb = c.both + c.b_only;
  const double pa = static_cast<double>(ka) / static_cast<double>(N),
               pb = static_cast<double>(kb) / static_cast<double>(N);
  const Interval wa = Wilson(ka, N, confidence), wb = Wilson(kb, N, confidence);
  // phi: the correlation of the paired outcomes (0 when a margin is empty).
  const double a = static_cast<double>(c.both), b = static_cast<double>(c.a_only), cc = static_cast<double>(c.b_only),
               d = static_cast<double>(c.neither);
  const double denom = std::sqrt((a + b) * (cc + d) * (a + cc) * (b + d));
  const double phi = denom > 0 ? (a * d - b * cc) / denom : 0.0;
  const double dl = std::sqrt(
      std::max(0.0, (pa - wa.lo) * (pa - wa.lo) - 2 * phi * (pa - wa.lo) * (wb.hi - pb) + (wb.hi - pb) * (wb.hi - pb)));
  const double du = std::sqrt(
      std::max(0.0, (wa.hi - pa) * (wa.hi - pa) - 2 * phi * (wa.hi - pa) * (pb - wb.lo) + (pb - wb.lo) * (pb - wb.lo)));
  const double diff = pa - pb;
  return {std::max(-1.0, diff - dl), std::min(1.0, diff + du)};
}

MeanInterval StudentT(std::span<const double> x, double confidence) {
  if (x.empty()) throw std::invalid_argument("StudentT: no values");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must be in (0, 1)");
  MeanInterval m;
  m.n = static_cast<long>(x.size());
  m.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(m.n);
  m.ci = {m.mean, m.mean};
  if (m.n < 2) {
    m.p = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  double ss = 0.0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / static_cast<double>(m.n - 1));
  const double se = m.sd / std::sqrt(static_cast<double>(m.n));
  if (se == 0.0) {  // every value the same: no spread to test against (NaN, left out of Holm)
    m.p = m.mean == 0.0 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  const boost::math::students_t_distribution<double> t(static_cast<double>(m.n - 1));
  const double q = boost::math::quantile(t, 0.5 + 0.5 * confidence);
  m.ci = {m.mean - q * se, m.mean + q * se};
  m.p = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(t, std::fabs(m.mean / se))));
  return m;
}

double EquivalenceP(std::span<const double> x, double margin) {
  const MeanInterval m = x.empty() ? MeanInterval{} : StudentT(x);
  if (m.n < 2 || !(margin > 0.0) || m.sd == 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double se = m.sd / std::sqrt(static_cast<double>(m.n));
  const boost::math::students_t_distribution<double> t(static_cast<double>(m.n - 1));
  const double p_low = boost::math::cdf(boost::math::complement(t, (m.mean + margin) / se));  // H0: mean <= -margin
  const double p_high = boost::math::cdf(t, (m.mean - margin) / se);                          // H0: mean >= +margin
  return std::max(p_low, p_high);
}

namespace {

// Indices of the p-values that are in the family (not NaN), by ascending p (ties keep their order).
std::vector<std::size_t> FamilyByP(std::span<const double> p) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isnan(p[i])) idx.push_back(i);
  }
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  return idx;
}

}  // namespace

std::vector<double> Holm(std::span<const double> p) {
  const std::vector<std::size_t> idx = FamilyByP(p);
  std::vector<double> out(p.begin(), p.end());
  const double m = static_cast<double>(idx.size());
  double running = 0.0;
  for (std::size_t r = 0; r < idx.size(); ++r) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(r)) * p[idx[r]]));
    out[idx[r]] = running;
  }
  return out;
}

std::vector<double> BenjaminiHochberg(std::span<const double> p) {
  const std::vector<std::size_t> idx = FamilyByP(p);
  std::vector<double> out(p.begin(), p.end());
  const double m = static_cast<double>(idx.size());
  double running = 1.0;  // step up: the running minimum of m / rank x p from the largest p down
  for (std::size_t r = idx.size(); r-- > 0;) {
    running = std::min(running, m / static_cast<double>(r + 1) * p[idx[r]]);
    out[idx[r]] = running;
  }
  return out;
}

std::vector<double> EBenjaminiHochberg(std::span<const double> e) {
  std::vector<double> p;
  for (const double v : e) p.push_back(std::isnan(v) ? v : (v > 1.0 ? 1.0 / v : 1.0));
  return BenjaminiHochberg(p);
}

std::vector<SurvivalPoint> KaplanMeier(std::span<const TimeToEvent> times) {
  std::vector<TimeToEvent> sorted(times.begin(), times.end());
  std::sort(sorted.begin(), sorted.end(), [](const TimeToEvent& a, const TimeToEvent& b) {
    return a.time != b.time ? a.time < b.time : (!a.censored && b.censored);
  });
  std::vector<SurvivalPoint> curve;
  long at_risk = static_cast<long>(sorted.size());
  double s = 1.0;
  for (std::size_t i = 0; i < sorted.size();) {
    const int t = sorted[i].time;
    long events = 0, leaving = 0;
    for (; i < sorted.size() && sorted[i].time == t; ++i, ++leaving) events += !sorted[i].censored;
    if (events > 0) {
      s *= 1.0 - static_cast<double>(events) / static_cast<double>(at_risk);
      curve.push_back({t, s, at_risk});
    }
    at_risk -= leaving;
  }
  return curve;
}

int SurvivalQuantile(const std::vector<SurvivalPoint>& curve, double q) {
  for (const auto& p : curve) {
    if (p.survival <= 1.0 - q + 1e-12) return p.time;
  }
  return -1;
}

double SurvivalAt(const std::vector<SurvivalPoint>& curve, int t) {
  double s = 1.0;
  for (const auto& p : curve) {
    if (p.time > t) break;
    s = p.survival;
  }
  return s;
}

}  // namespace mmrl::reports
