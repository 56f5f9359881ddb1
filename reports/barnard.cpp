#include "reports/barnard.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mmrl::reports {
namespace {

// The pooled score statistic of table (x1, x2); 0 where the two rates are equal.
double Score(long x1, long n1, long x2, long n2) {
  if (x1 * n2 == x2 * n1) return 0.0;
  const double p = static_cast<double>(x1 + x2) / static_cast<double>(n1 + n2);
  const double var = p * (1.0 - p) * (1.0 / static_cast<double>(n1) + 1.0 / static_cast<double>(n2));
  return (static_cast<double>(x1) / static_cast<double>(n1) - static_cast<double>(x2) / static_cast<double>(n2)) /
         std::sqrt(var);
}

// x2 = lo..hi (inclusive) of row x1 are in the rejection region.
struct Run {
  long x1, lo, hi;
};

// Bin(x; n, pi) for x = 0..n, by the ratio recurrence outwards from the mode (one exp per call,
// not n + 1); terms below 1e-300 are set to 0 (they would only turn subnormal and slow).
class BinomialPmf {
 public:
  explicit BinomialPmf(long n) : n_(n), up_(static_cast<std::size_t>(n)), down_(static_cast<std::size_t>(n + 1)) {
    for (long x = 0; x < n; ++x) up_[x] = static_cast<double>(n - x) / static_cast<double>(x + 1);
    for (long x = 1; x <= n; ++x) down_[x] = static_cast<double>(x) / static_cast<double>(n - x + 1);
  }

  // Fills out[0..n] for 0 < pi < 1.
  void Fill(double pi, std::vector<double>& out) const {
    constexpr double kTiny = 1e-300;
    const double nd = static_cast<double>(n_);
    const long m = std::clamp(static_cast<long>(std::floor((nd + 1) * pi)), 0L, n_);
    const double md = static_cast<double>(m);
    out[m] = std::exp(std::lgamma(nd + 1) - std::lgamma(md + 1) - std::lgamma(nd - md + 1) + md * std::log(pi) +
                      (nd - md) * std::log1p(-pi));
    const double odds = pi / (1 - pi);
    for (long x = m; x < n_; ++x) out[x + 1] = out[x] < kTiny ? 0.0 : out[x] * up_[x] * odds;
    for (long x = m; x > 0; --x) out[x - 1] = out[x] < kTiny ? 0.0 : out[x] * down_[x] / odds;
  }

 private:
  long n_;
  std::vector<double> up_, down_;  // C(n, x+1) / C(n, x) and C(n, x-1) / C(n, x)
};

class NullProbability {
 public:
  NullProbability(std::vector<Run> runs, long n1, long n2)
      : runs_(std::move(runs)),
        n1_(n1),
        n2_(n2),
        arm1_(n1),
        arm2_(n2),
        pmf1_(static_cast<std::size_t>(n1 + 1)),
        pmf2_(static_cast<std::size_t>(n2 + 1)),
        below_(static_cast<std::size_t>(n2 + 2)),
        above_(static_cast<std::size_t>(n2 + 2)) {}

  // P(region | pi) for pi in [0, 1].
  double operator()(double pi) {
    if (pi <= 0.0 || pi >= 1.0) return Contains(pi <= 0.0 ? 0 : n1_, pi <= 0.0 ? 0 : n2_) ? 1.0 : 0.0;
    arm1_.Fill(pi, pmf1_);
    arm2_.Fill(pi, pmf2_);
    // below_[x] = P(X2 < x), above_[x] = P(X2 >= x): a run's mass from whichever side is small,
    // so tail runs keep their relative precision.
    below_[0] = 0.0;
    for (long x = 0; x <= n2_; ++x) below_[x + 1] = below_[x] + pmf2_[x];
    above_[n2_ + 1] = 0.0;
    for (long x = n2_; x >= 0; --x) above_[x] = above_[x + 1] + pmf2_[x];
    double sum = 0.0;
    for (const Run& r : runs_) {
      const double mass =
          below_[r.hi + 1] <= above_[r.lo] ? below_[r.hi + 1] - below_[r.lo] : above_[r.lo] - above_[r.hi + 1];
      sum += pmf1_[r.x1] * mass;
    }
    return std::min(1.0, sum);
  }

 private:
  bool Contains(long x1, long x2) const {
    return std::any_of(runs_.begin(), runs_.end(),
                       [&](const Run& r) { return r.x1 == x1 && r.lo <= x2 && x2 <= r.hi; });
  }

  std::vector<Run> runs_;
  long n1_, n2_;
  BinomialPmf arm1_, arm2_;
  std::vector<double> pmf1_, pmf2_, below_, above_;
};

// The tables at least as extreme as the observed statistic t, as runs per row. Compared as
// T^2 = diff^2 / var against t^2 (no square root or division per table) plus the sign of diff.
std::vector<Run> Region(long n1, long n2, double t, Alternative alternative) {
  // Ties within a relative 1e-7 of |t| count as extreme (both bounds squared).
  const double lo2 = t * t * (1 - 2e-7), hi2 = t * t * (1 + 2e-7);
  const double inv1 = 1.0 / static_cast<double>(n1), inv2 = 1.0 / static_cast<double>(n2);
  const double invn = 1.0 / static_cast<double>(n1 + n2);
  auto extreme = [&](long x1, long x2) {
    const bool less = alternative == Alternative::kLess, greater = alternative == Alternative::kGreater;
    if (x1 * n2 == x2 * n1) return less ? t >= 0 : greater ? t <= 0 : t == 0;  // T = 0
    const double diff = static_cast<double>(x1) * inv1 - static_cast<double>(x2) * inv2;
    const double p = static_cast<double>(x1 + x2) * invn;
    const double d2 = diff * diff, var = p * (1 - p) * (inv1 + inv2);
    const bool at_least = d2 >= lo2 * var, at_most = d2 <= hi2 * var;          // |T| >= |t|, |T| <= |t|
    if (less) return diff < 0 ? (t >= 0 || at_least) : (t > 0 && at_most);     // T <= t
    if (greater) return diff > 0 ? (t <= 0 || at_least) : (t < 0 && at_most);  // T >= t
    return at_least;
  };
  std::vector<Run> runs;
  for (long x1 = 0; x1 <= n1; ++x1) {
    long start = -1;
    for (long x2 = 0; x2 <= n2 + 1; ++x2) {
      const bool in = x2 <= n2 && extreme(x1, x2);
      if (in && start < 0) start = x2;
      if (!in && start >= 0) {
        runs.push_back({x1, start, x2 - 1});
        start = -1;
      }
    }
  }
  return runs;
}

// Maximises f on [a, b] by golden-section search; returns (argmax, max).
template <class F>
std::pair<double, double> GoldenMax(F& f, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 40; ++i) {
    if (fc >= fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return fc >= fd ? std::pair{c, fc} : std::pair{d, fd};
}

}  // namespace

BarnardResult BarnardExact(long k1, long n1, long k2, long n2, Alternative alternative) {
  if (n1 < 1 || n2 < 1 || k1 < 0 || k2 < 0 || k1 > n1 || k2 > n2) {
    throw std::invalid_argument("BarnardExact: need n1, n2 >= 1 and 0 <= k <= n in each arm");
  }
  if (static_cast<double>(n1 + 1) * static_cast<double>(n2 + 1) > kBarnardMaxTables) {
    throw std::invalid_argument("BarnardExact: (n1 + 1)(n2 + 1) must be <= 1e8 (about 10000 trials per arm)");
  }
  BarnardResult result;
  result.statistic = Score(k1, n1, k2, n2);
  NullProbability f(Region(n1, n2, result.statistic, alternative), n1, n2);

  constexpr int kGrid = 1000, kRefined = 8;
  std::vector<double> value(kGrid + 1);
  for (int i = 0; i <= kGrid; ++i) value[i] = f(static_cast<double>(i) / kGrid);
  std::vector<int> peaks;  // local maxima of the grid, highest first
  for (int i = 0; i <= kGrid; ++i) {
    if ((i == 0 || value[i] >= value[i - 1]) && (i == kGrid || value[i] >= value[i + 1])) peaks.push_back(i);
  }
  std::sort(peaks.begin(), peaks.end(), [&](int a, int b) { return value[a] > value[b]; });
  result.nuisance = static_cast<double>(peaks.front()) / kGrid;
  result.p = value[peaks.front()];
  for (std::size_t j = 0; j < peaks.size() && j < kRefined; ++j) {
    const int i = peaks[j];
    const auto [x, fx] = GoldenMax(f, static_cast<double>(std::max(i - 1, 0)) / kGrid,
                                   static_cast<double>(std::min(i + 1, kGrid)) / kGrid);
    if (fx > result.p) result = {result.statistic, fx, x};
  }
  return result;
}

}  // namespace mmrl::reports
