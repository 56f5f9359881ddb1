// The adaptive budget's stopping rule: the e-process is the Beta(1/2, 1/2) mixture it claims to
// be, it is a martingale under the null, and stopping at E >= 1/alpha keeps the type-I error at
// most alpha however often one looks (simulated), while looking repeatedly with a fixed-n test
// (McNemar at every block) does not. Under an alternative it stops early.
#include "bench/experiment/sequential.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "reports/stats.h"

namespace mmrl::bench {
namespace {

PairedEProcess With(long agent_wins, long baseline_wins, long concordant = 0) {
  PairedEProcess e;
  for (long i = 0; i < agent_wins; ++i) e.Add(true, false);
  for (long i = 0; i < baseline_wins; ++i) e.Add(false, true);
  for (long i = 0; i < concordant; ++i) e.Add(i % 2 == 0, i % 2 == 0);
  return e;
}

// The mixture by quadrature: theta = sin^2(phi) makes Beta(1/2, 1/2) uniform in phi on (0, pi/2).
double MixtureByQuadrature(long s, long f) {
  const int steps = 200000;
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double phi = (i + 0.5) / steps * std::numbers::pi / 2, theta = std::sin(phi) * std::sin(phi);
    sum += std::exp(s * std::log(2 * theta) + f * std::log(2 * (1 - theta)));
  }
  return sum / steps;
}

TEST(PairedEProcess, IsTheBetaMixtureLikelihoodRatioOfTheDiscordantPairs) {
  EXPECT_DOUBLE_EQ(PairedEProcess().E(), 1.0);
  EXPECT_DOUBLE_EQ(With(0, 0, 50).E(), 1.0) << "concordant pairs carry nothing";
  for (const auto& [s, f] : {std::pair{8L, 2L}, {3L, 3L}, {0L, 12L}, {25L, 9L}}) {
    EXPECT_NEAR(With(s, f, 7).E() / MixtureByQuadrature(s, f), 1.0, 1e-6) << s << " wins, " << f << " losses";
    EXPECT_DOUBLE_EQ(With(s, f).E(), With(f, s).E()) << "two-sided: symmetric in the agent and the baseline";
  }
  EXPECT_TRUE(With(20, 2).Decided(0.05));
  EXPECT_FALSE(With(5, 3).Decided(0.05));
  EXPECT_THROW(PairedEProcess().Decided(1.0), std::invalid_argument);
}

TEST(PairedEProcess, IsAMartingaleUnderTheNull) {
  // Under H0 the next discordant pair is a win or a loss with probability 1/2 each.
  for (long s = 0; s <= 30; s += 3) {
    for (long f = 0; f <= 30; f += 5) {
      const double now = With(s, f).E(), next = 0.5 * With(s + 1, f).E() + 0.5 * With(s, f + 1).E();
      EXPECT_NEAR(next / now, 1.0, 1e-12) << s << " " << f;
    }
  }
}

// How often a rule rejects, and how many trials it takes, over paired streams in which the agent
// succeeds with p_agent and the baseline with p_base (correlated through a shared uniform draw).
struct Simulated {
  double rejected = 0.0, mean_trials = 0.0, naive_rejected = 0.0;
};

Simulated Simulate(double p_agent, double p_base, int replications, int budget, int block, double alpha) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long rejected = 0, naive = 0, trials = 0;
  for (int r = 0; r < replications; ++r) {
    PairedEProcess e;
    reports::PairedCounts pairs;
    bool stopped = false, naive_stopped = false;
    for (int t = 1; t <= budget; ++t) {
      const double shared = u(rng), own = u(rng);
      const double x = u(rng) < 0.6 ? shared : own;  // 60% of trials share the draw: positively correlated
      const bool a = x < p_agent, b = shared < p_base;
      if (!stopped) e.Add(a, b);
      if (a && b)
        ++pairs.both;
      else if (a)
        ++pairs.a_only;
      else if (b)
        ++pairs.b_only;
      else
        ++pairs.neither;
      if (t % block != 0) continue;
      if (!stopped && e.Decided(alpha)) {
        stopped = true;
        ++rejected;
        trials += t;
      }
      if (!naive_stopped && reports::McNemarExact(pairs) < alpha) {  // the rule it replaces: peek with a fixed-n test
        naive_stopped = true;
        ++naive;
      }
    }
    if (!stopped) trials += budget;
  }
  const double n = replications;
  return {rejected / n, trials / n, naive / n};
}

TEST(AdaptiveBudget, TypeOneErrorStaysBelowAlphaAtAnyNumberOfLooks) {
  // Equal success probabilities (different marginals of the pair are not needed for H0: the
  // discordant pairs are wins with probability 1/2 exactly when the two rates are equal).
  const int replications = 10000;
  const Simulated s = Simulate(0.6, 0.6, replications, 1000, 50, 0.05);
  std::printf("type-I error over %d null streams, 20 looks: e-process %.4f, McNemar at every look %.4f\n", replications,
              s.rejected, s.naive_rejected);
  const double se = std::sqrt(0.05 * 0.95 / replications);
  EXPECT_LE(s.rejected, 0.05 + 3 * se) << "anytime-valid: at most alpha however often it looks (20 looks here)";
  EXPECT_GT(s.naive_rejected, 0.05 + 3 * se)
      << "the simulation can see an inflated error: McNemar at every one of 20 looks rejects too often ("
      << s.naive_rejected << ")";
}

TEST(AdaptiveBudget, StopsEarlyWhenTheDifferenceIsLarge) {
  const Simulated s = Simulate(0.8, 0.6, 1000, 1000, 100, 0.05);
  std::printf("0.8 vs 0.6: decided %.3f, mean trials %.0f of 1000\n", s.rejected, s.mean_trials);
  EXPECT_GT(s.rejected, 0.95) << "a 20-point difference is decided";
  EXPECT_LT(s.mean_trials, 400) << "well before the 1000-trial budget";
  const Simulated small = Simulate(0.62, 0.6, 300, 1000, 100, 0.05);
  EXPECT_GT(small.mean_trials, 900) << "a 2-point difference mostly runs the whole budget";
}

}  // namespace
}  // namespace mmrl::bench
