// The identifiability estimator against synthetic processes whose answers are known in closed
// form: KL and mutual information of fixed categorical laws, the Bayes filter's accuracy between
// two coins, and a process where the behaviours are the same (everything at chance, KL 0).
#include "core/identifiability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"

namespace mmrl::core {
namespace {

using Laws = std::vector<std::vector<std::vector<double>>>;  // [b][x][y], the same for every action

int Draw(const std::vector<double>& p, Rng& rng) {
  double u = rng.Uniform();
  for (std::size_t y = 0; y + 1 < p.size(); ++y) {
    if (u < p[y]) return static_cast<int>(y);
    u -= p[y];
  }
  return static_cast<int>(p.size()) - 1;
}

// A synthetic process: contexts drawn uniformly and independently every step (so the share of a
// behaviour in a context is 1/B), the behaviour redrawn uniformly every `period` steps.
struct Synthetic {
  Laws laws;
  int actions = 2;
  int period = 10;
  int episode_steps = 40;
  double sticky = 0.0;  // chance a step keeps the previous step's context (correlated steps within an episode)
  bool tilted = false;  // behaviour b draws context b with probability 1/2 (else uniformly): w_b(x) not uniform

  int B() const { return static_cast<int>(laws.size()); }
  int X() const { return static_cast<int>(laws[0].size()); }
  int Y() const { return static_cast<int>(laws[0][0].size()); }

  std::vector<LabelledStep> Steps(int episodes, std::uint64_t seed, BehaviourCounts* counts = nullptr) const {
    Rng rng(seed);
    std::vector<LabelledStep> out;
    for (int e = 0; e < episodes; ++e) {
      int b = 0, x = 0;
      for (int t = 0; t < episode_steps; ++t) {
        if (t % period == 0) b = rng.Index(B());
        if (t == 0 || rng.Uniform() >= sticky) x = tilted && rng.Uniform() < 0.5 ? b % X() : rng.Index(X());
        const int a = rng.Index(actions);
        const int y = Draw(laws[static_cast<std::size_t>(b)][static_cast<std::size_t>(x)], rng);
        if (counts)
          counts->Add(b, x, a, y);
        else
          out.push_back({e, x, static_cast<std::int16_t>(x), static_cast<std::int16_t>(a), static_cast<std::int16_t>(y),
                         static_cast<std::int16_t>(b), static_cast<std::int16_t>(t % period),
                         static_cast<std::int16_t>(y), 1, t / period});
      }
    }
    return out;
  }

  // Fit on `fit_episodes` split into 4 groups, test on `test_episodes`.
  Identifiability Estimate(int fit_episodes, int test_episodes, std::uint64_t seed) const {
    std::vector<BehaviourCounts> fit(4, BehaviourCounts(B(), X(), actions, Y()));
    for (std::size_t g = 0; g < fit.size(); ++g) Steps(fit_episodes / 4, seed * 8 + g, &fit[g]);
    const auto test = Steps(test_episodes, seed * 8 + 7);
    return EstimateIdentifiability(fit, test, 0.5, period);
  }

  double KL(int i, int j) const {
    double d = 0.0;
    for (int x = 0; x < X(); ++x) {
      for (int y = 0; y < Y(); ++y) {
        const double p = laws[i][x][y], q = laws[j][x][y];
        d += p * std::log(p / q);
      }
    }
    return d / X();
  }

  // P(x | b) of the context draw, and I(B; Y | X) = sum_x P(x) sum_b P(b|x) KL(P_b(.|x) || sum_j P(j|x) P_j(.|x)).
  double ContextGivenBehaviour(int x, int b) const { return tilted ? 0.5 * (x == b % X()) + 0.5 / X() : 1.0 / X(); }
  double MI() const {
    double d = 0.0;
    for (int x = 0; x < X(); ++x) {
      double px = 0.0;
      for (int b = 0; b < B(); ++b) px += ContextGivenBehaviour(x, b) / B();
      for (int y = 0; y < Y(); ++y) {
        double m = 0.0;
        for (int b = 0; b < B(); ++b) m += ContextGivenBehaviour(x, b) / B() / px * laws[b][x][y];
        for (int b = 0; b < B(); ++b) {
          d += ContextGivenBehaviour(x, b) / B() * laws[b][x][y] * std::log(laws[b][x][y] / m);
        }
      }
    }
    return d;
  }
};

Synthetic ThreeBehaviours() {
  Synthetic s;
  s.laws = {{{0.7, 0.2, 0.1}, {0.3, 0.4, 0.3}, {0.2, 0.2, 0.6}, {0.5, 0.25, 0.25}},
            {{0.6, 0.3, 0.1}, {0.3, 0.3, 0.4}, {0.25, 0.15, 0.6}, {0.4, 0.3, 0.3}},
            {{0.65, 0.15, 0.2}, {0.2, 0.5, 0.3}, {0.2, 0.3, 0.5}, {0.5, 0.2, 0.3}}};
  return s;
}

TEST(Identifiability, KlAndMutualInformationMatchClosedForm) {
  const Synthetic s = ThreeBehaviours();
  const Identifiability r = s.Estimate(20000, 5000, 11);
  ASSERT_EQ(r.behaviours, 3);
  EXPECT_EQ(r.test_steps, 5000L * 40);
  EXPECT_EQ(r.test_episodes, 5000);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Estimate& e = r.kl[i][j];
      if (i == j) {
        EXPECT_EQ(e.mean, 0.0);
        continue;
      }
      const double truth = s.KL(i, j);
      ASSERT_GT(truth, 0.005);
      EXPECT_GT(e.se, 0.0);
      EXPECT_LT(e.se, 0.1 * truth) << i << " " << j;  // the estimate is informative
      EXPECT_NEAR(e.mean, truth, 4 * e.se) << "KL(" << i << "||" << j << ")";
    }
  }
  EXPECT_NEAR(r.mutual_information.mean, s.MI(), 4 * r.mutual_information.se);
  for (double share : r.behaviour_share) EXPECT_NEAR(share, 1.0 / 3, 0.01);
}

TEST(Identifiability, MutualInformationWeighsBehavioursByTheirShareInEachContext) {
  // Behaviour b favours context b: the mixture each step is scored against is weighted by the
  // behaviours' shares in that context (w_b(x, a)), not uniformly; KL is unaffected.
  Synthetic s = ThreeBehaviours();
  s.tilted = true;
  const Identifiability r = s.Estimate(20000, 5000, 17);
  Synthetic flat = ThreeBehaviours();
  EXPECT_GT(std::abs(s.MI() - flat.MI()), 10 * r.mutual_information.se);  // the test can tell the two apart
  EXPECT_NEAR(r.mutual_information.mean, s.MI(), 4 * r.mutual_information.se);
}

TEST(Identifiability, FilterAccuracyMatchesTheTwoCoinClosedForm) {
  Synthetic s;
  const double q = 0.35;
  s.laws = {{{1 - q, q}}, {{q, 1 - q}}};  // one context; behaviour 0 emits 1 with probability q
  s.period = 12;
  s.episode_steps = 48;
  const Identifiability r = s.Estimate(20000, 20000, 5);
  ASSERT_EQ(r.accuracy_by_age.size(), 12u);
  EXPECT_DOUBLE_EQ(r.accuracy_by_age[0].mean, 0.5);  // no evidence yet: a tie, credit shared
  double mean = 0.0;
  for (int k = 0; k < 12; ++k) {
    const double exact = TwoCoinAccuracy(q, k);
    mean += exact / 12;
    const Estimate& e = r.accuracy_by_age[static_cast<std::size_t>(k)];
    EXPECT_NEAR(e.mean, exact, 4 * e.se + 1e-12) << "after " << k << " draws";
  }
  EXPECT_NEAR(r.accuracy.mean, mean, 4 * r.accuracy.se);
  EXPECT_GT(r.accuracy_by_age[11].mean, 0.8);  // the evidence accumulates
  // The information held after k draws: log 2 + E[log posterior of the truth], in closed form.
  for (int k : {0, 1, 4, 11}) {
    double info = std::log(2.0);
    for (int m = 0; m <= k; ++m) {  // m draws favour the truth
      const double pm = std::exp(std::lgamma(k + 1.0) - std::lgamma(m + 1.0) - std::lgamma(k - m + 1.0) +
                                 m * std::log(1 - q) + (k - m) * std::log(q));
      const double llr = (2 * m - k) * std::log((1 - q) / q);
      info += pm * -std::log1p(std::exp(-llr));
    }
    const Estimate& e = r.information_by_age[static_cast<std::size_t>(k)];
    EXPECT_NEAR(e.mean, info, 4 * e.se + 1e-12) << "after " << k << " draws";
  }
  EXPECT_NEAR(r.kl[0][1].mean, (1 - 2 * q) * std::log((1 - q) / q), 4 * r.kl[0][1].se);
}

TEST(TwoCoinAccuracy, KnownValues) {
  EXPECT_DOUBLE_EQ(TwoCoinAccuracy(0.3, 0), 0.5);
  EXPECT_NEAR(TwoCoinAccuracy(0.3, 1), 0.7, 1e-15);
  EXPECT_NEAR(TwoCoinAccuracy(0.3, 2), 0.49 + 0.5 * 0.42, 1e-15);  // 0.7^2 + half the 2 x 0.7 x 0.3 tie
  EXPECT_NEAR(TwoCoinAccuracy(0.3, 3), 0.343 + 3 * 0.49 * 0.3, 1e-15);
  EXPECT_THROW(TwoCoinAccuracy(0.5, 3), std::invalid_argument);
}

// Pinned steps (the opponent driven but not moving) are counted per behaviour, and the filter's
// accuracy on the others is scored on exactly those. The filter decides a step from the draw's
// transitions before it: at age 0 a tie (half credit), after that right on every step here (the
// pinned outcomes, 0 under behaviour 1, come too late to overturn its first 1s).
TEST(Identifiability, PinnedStepsAreCountedAndLeftOutOfTheUnpinnedAccuracy) {
  BehaviourCounts fit(2, 1, 1, 2);  // behaviour 0 emits outcome 0, behaviour 1 outcome 1
  for (int n = 0; n < 1000; ++n) fit.Add(0, 0, 0, 0), fit.Add(1, 0, 0, 1);
  std::vector<LabelledStep> test;
  for (int e = 0; e < 40; ++e) {
    const int b = e % 2;
    for (int t = 0; t < 4; ++t) {
      LabelledStep s;
      s.episode = e;
      s.behaviour = static_cast<std::int16_t>(b);
      s.age = static_cast<std::int16_t>(t);
      s.pinned = b == 1 && t >= 2;  // behaviour 1's late steps pinned: they look like behaviour 0's
      s.y = static_cast<std::int16_t>(s.pinned ? 0 : b);
      test.push_back(s);
    }
  }
  const Identifiability r = EstimateIdentifiability(fit, test, 1.0, 100);
  ASSERT_EQ(r.pinned_share.size(), 2u);
  EXPECT_DOUBLE_EQ(r.pinned_share[0], 0.0);
  EXPECT_DOUBLE_EQ(r.pinned_share[1], 0.5);
  EXPECT_EQ(r.accuracy.steps, 160);
  EXPECT_EQ(r.accuracy_unpinned.steps, 120);
  EXPECT_NEAR(r.accuracy.mean, (40 * 0.5 + 120) / 160.0, 1e-12);
  // Unpinned: behaviour 0's 80 steps (20 ties) and behaviour 1's first two (20 ties of 40).
  EXPECT_NEAR(r.accuracy_unpinned.mean, (120 - 0.5 * 40) / 120.0, 1e-12);
}

TEST(Identifiability, IdenticalBehavioursSitAtChance) {
  Synthetic s = ThreeBehaviours();
  s.laws = {s.laws[0], s.laws[0], s.laws[0]};
  const Identifiability r = s.Estimate(20000, 5000, 3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) EXPECT_NEAR(r.kl[i][j].mean, 0.0, 4 * r.kl[i][j].se);
    }
  }
  EXPECT_NEAR(r.mutual_information.mean, 0.0, 4 * r.mutual_information.se);
  EXPECT_NEAR(r.accuracy.mean, 1.0 / 3, 4 * r.accuracy.se);
  EXPECT_LT(r.accuracy.se, 0.01);
}

// Over independent replications, the z-scores (estimate - truth) / standard error spread like a
// standard normal's: the standard error neither hides nor inflates the noise (one half or twice
// the true one would give a spread of 2 or 0.5). Once where the test set's noise dominates, once
// where the fit set's does (the laws estimated from little data).
void ExpectHonestErrors(int fit_episodes, int test_episodes, bool fit_dominates) {
  const Synthetic s = ThreeBehaviours();
  const double truth = s.KL(0, 1);
  const int reps = 40;
  double sum = 0.0, sum2 = 0.0, fit_share = 0.0;
  for (int rep = 0; rep < reps; ++rep) {
    const Identifiability r = s.Estimate(fit_episodes, test_episodes, 1000 + rep);
    const Estimate& e = r.kl[0][1];
    const double z = (e.mean - truth) / e.se;
    sum += z;
    sum2 += z * z;
    fit_share += e.se_fit * e.se_fit / (e.se * e.se) / reps;
  }
  const double mean = sum / reps;
  const double sd = std::sqrt((sum2 - reps * mean * mean) / (reps - 1));
  EXPECT_GT(sd, 0.6);  // the spread of 40 standard normals' sd: 1 +- 0.11
  EXPECT_LT(sd, 1.45);
  EXPECT_LT(std::abs(mean), 0.6);  // no bias worth a standard error
  if (fit_dominates)
    EXPECT_GT(fit_share, 0.6);
  else
    EXPECT_LT(fit_share, 0.4);
}

TEST(Identifiability, ExtrapolationRemovesTheSmallFitBias) {
  // Identical behaviours, laws fitted on little data: the held-out mutual information of the
  // noisy laws is below 0 (each behaviour's law is noisier than their mixture); extrapolated to
  // infinite fit data it is 0. Averaged over replications, with the replications' own spread as
  // the yardstick.
  Synthetic s = ThreeBehaviours();
  s.laws = {s.laws[0], s.laws[0], s.laws[0]};
  const int reps = 20;
  std::vector<double> raw, extrapolated;
  for (int rep = 0; rep < reps; ++rep) {
    const Identifiability r = s.Estimate(200, 2000, 500 + rep);
    raw.push_back(r.mutual_information.raw);
    extrapolated.push_back(r.mutual_information.mean);
  }
  const auto mean_se = [&](const std::vector<double>& v) {
    double m = 0.0, m2 = 0.0;
    for (double x : v) m += x / reps, m2 += x * x / reps;
    return std::pair{m, std::sqrt((m2 - m * m) * reps / (reps - 1) / reps)};
  };
  const auto [raw_mean, raw_se] = mean_se(raw);
  const auto [mean, se] = mean_se(extrapolated);
  EXPECT_LT(raw_mean, -5 * raw_se);
  EXPECT_NEAR(mean, 0.0, 3 * se);
  EXPECT_LT(std::abs(mean), 0.25 * std::abs(raw_mean));
}

TEST(Identifiability, StandardErrorsAreHonestWhenTheTestSetIsSmall) { ExpectHonestErrors(16000, 400, false); }

TEST(Identifiability, StandardErrorsAreHonestWhenTheFitIsSmall) { ExpectHonestErrors(200, 2000, true); }

TEST(Identifiability, StandardErrorsAreHonestWhenStepsAreCorrelated) {
  // Contexts persist within an episode (90% of steps keep the last one): steps are not
  // independent, and the episode-clustered standard errors must still match the spread over
  // replications, for the KL and for the filter's accuracy (whose steps within a draw are as
  // dependent as steps get).
  Synthetic s = ThreeBehaviours();
  s.sticky = 0.9;
  const double truth = s.KL(0, 1);
  const int reps = 40;
  double sum = 0.0, sum2 = 0.0, sum_acc = 0.0, sum_acc2 = 0.0;
  std::vector<double> acc;
  for (int rep = 0; rep < reps; ++rep) {
    const Identifiability r = s.Estimate(16000, 400, 3000 + rep);
    const double z = (r.kl[0][1].mean - truth) / r.kl[0][1].se;
    sum += z, sum2 += z * z;
    acc.push_back(r.accuracy.mean);
    sum_acc += r.accuracy.se / reps;
  }
  const double sd = std::sqrt((sum2 - sum * sum / reps) / (reps - 1));
  EXPECT_GT(sd, 0.6);
  EXPECT_LT(sd, 1.45);
  // The accuracy's spread over replications against its mean standard error.
  double m = 0.0;
  for (double a : acc) m += a / reps;
  for (double a : acc) sum_acc2 += (a - m) * (a - m) / (reps - 1);
  EXPECT_GT(std::sqrt(sum_acc2) / sum_acc, 0.6);
  EXPECT_LT(std::sqrt(sum_acc2) / sum_acc, 1.45);
}

TEST(Identifiability, TheFilterResetsAtEveryDraw) {
  // Decisions that span several control steps: a new draw can start at any age. Episode 0 has
  // two draws of behaviour 0 and 1; the second starts at age 2 (its first decision began 2 steps
  // after the redraw). With no evidence of its own yet, its first step is a tie (credit 1/2),
  // whatever the first draw's transitions said.
  BehaviourCounts fit(2, 1, 1, 2);
  for (int k = 0; k < 90; ++k) fit.Add(0, 0, 0, 0), fit.Add(1, 0, 0, 1);
  for (int k = 0; k < 10; ++k) fit.Add(0, 0, 0, 1), fit.Add(1, 0, 0, 0);
  const std::vector<LabelledStep> test = {{0, 0, 0, 0, 0, 0, 0, 0, 3, 0},
                                          {0, 0, 0, 0, 0, 0, 3, 0, 3, 0},
                                          {0, 0, 0, 0, 1, 1, 2, 0, 2, 1},
                                          {0, 0, 0, 0, 1, 1, 4, 0, 2, 1}};
  const Identifiability r = EstimateIdentifiability(fit, test, 0.5, 10);
  EXPECT_DOUBLE_EQ(r.accuracy_by_age[2].mean, 0.5);  // the second draw's first step
  EXPECT_DOUBLE_EQ(r.accuracy_by_age[4].mean, 1.0);  // after one transition of its own
  EXPECT_DOUBLE_EQ(r.information_by_age[2].mean, 0.0);
  EXPECT_THROW(
      EstimateIdentifiability(
          fit, std::vector<LabelledStep>{{1, 0, 0, 0, 0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 1, 0}}, 0.5, 10),
      std::invalid_argument);
}

TEST(Identifiability, SettledOnlyWithEnoughFitData) {
  const Synthetic s = ThreeBehaviours();
  EXPECT_TRUE(Settled(s.Estimate(20000, 2000, 21)));
  Synthetic sparse = ThreeBehaviours();  // 64 contexts x 2 actions and 16 fit episodes: rows of a step or two
  std::vector<std::vector<double>> law;
  for (int copy = 0; copy < 16; ++copy) law.insert(law.end(), sparse.laws[1].begin(), sparse.laws[1].end());
  sparse.laws = {law, law, law};
  EXPECT_FALSE(Settled(sparse.Estimate(16, 4000, 21)));
  BehaviourCounts one(3, 4, 2, 3);  // a single fit group cannot show its own noise
  const Synthetic plain = ThreeBehaviours();
  plain.Steps(20000, 4, &one);
  EXPECT_FALSE(Settled(EstimateIdentifiability(one, plain.Steps(500, 5), 0.5, 10)));
}

TEST(Identifiability, AccuracyCountsControlSteps) {
  // One behaviour-0 step that lasts 3 control steps and is decided right (after evidence), one
  // that lasts 1 and is decided at a tie: accuracy (3 x 1 + 1 x 1/2) / 4, by age unweighted.
  BehaviourCounts fit(2, 1, 1, 2);
  for (int k = 0; k < 90; ++k) fit.Add(0, 0, 0, 0), fit.Add(1, 0, 0, 1);
  for (int k = 0; k < 10; ++k) fit.Add(0, 0, 0, 1), fit.Add(1, 0, 0, 0);
  const std::vector<LabelledStep> test = {{0, 0, 0, 0, 0, 0, 0, 0, 1}, {0, 0, 0, 0, 0, 0, 1, 0, 3}};
  const Identifiability r = EstimateIdentifiability(fit, test, 0.5, 10);
  EXPECT_DOUBLE_EQ(r.accuracy.mean, (0.5 * 1 + 1.0 * 3) / 4);
  EXPECT_DOUBLE_EQ(r.frames_per_step, 2.0);
  EXPECT_DOUBLE_EQ(r.accuracy_by_age[0].mean, 0.5);
  EXPECT_DOUBLE_EQ(r.accuracy_by_age[1].mean, 1.0);
}

TEST(Identifiability, RefusesStepsOutsideTheLaws) {
  BehaviourCounts fit(2, 3, 1, 3);
  const std::vector<LabelledStep> bad = {{0, 3, 0, 0, 1, 0, 0}};
  EXPECT_THROW(EstimateIdentifiability(fit, bad, 0.5, 10), std::invalid_argument);
  EXPECT_THROW(EstimateIdentifiability(fit, {}, 0.0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
