#include "core/self_assignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/rng.h"
#include "core/sticky_hmm.h"

namespace mmrl::core {
namespace {

// A process whose truth is known: the opponent walks over 6 sectors (one ring); under behaviour b
// its next cell is its cell + shift[b] (mod 6) with probability `keep`, else any of the 6 sectors
// uniformly. Actions are random and do not matter. The behaviour is redrawn uniformly every
// `period` steps (and at each episode start).
const CellLayout kCells{6, 1};
constexpr int kActions = 3;

TransitionStream Walk(const std::vector<int>& shift, double keep, int episodes, int steps, int period,
                      std::uint64_t seed) {
  Rng rng(seed);
  TransitionStream s;
  for (int e = 0; e < episodes; ++e) {
    int x = rng.Index(6), b = 0;
    for (int t = 0; t < steps; ++t) {
      if (t % period == 0) b = rng.Index(static_cast<int>(shift.size()));
      const int a = rng.Index(kActions);
      const int y = rng.Uniform() < keep ? (x + shift[static_cast<std::size_t>(b)]) % 6 : rng.Index(6);
      s.Add(x, a, y, b);
      x = y;
    }
    s.EndEpisode();
  }
  return s;
}

SelfAssignment Assign(const TransitionStream& s, const SelfAssignmentConfig& config = {}) {
  return AssignModules(s, kCells, kActions, 0.5, config);
}

SelfAssignmentConfig On(const std::string& criterion) {
  SelfAssignmentConfig config;
  config.criterion = criterion;
  return config;
}

// The known-law tests hold on both criteria.
class EitherCriterion : public ::testing::TestWithParam<std::string> {
 protected:
  SelfAssignmentConfig Config() const { return On(GetParam()); }
  SelfAssignment Assign(const TransitionStream& s) const { return AssignModules(s, kCells, kActions, 0.5, Config()); }
};
INSTANTIATE_TEST_SUITE_P(Criteria, EitherCriterion, ::testing::Values("heldout", "posterior"));

TEST_P(EitherCriterion, OneBehaviourIsNeverSplit) {
  int single = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto s = Walk({1}, 0.6, 300, 60, 1000, seed);
    const SelfAssignment a = Assign(s);
    single += a.modules == 1;
    EXPECT_EQ(a.label.size(), s.Steps());
    EXPECT_GE(a.proposals, 1) << "a second module was proposed and refused";
  }
  EXPECT_EQ(single, 10);
}

TEST_P(EitherCriterion, IdenticalBehavioursAreOneModule) {
  // Three labels, one law: nothing in the data separates them.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto s = Walk({2, 2, 2}, 0.6, 300, 60, 20, seed);
    EXPECT_EQ(Assign(s).modules, 1) << seed;
  }
}

void ExpectRecovered(const std::vector<int>& shift, int period, std::uint64_t seed,
                     const SelfAssignmentConfig& config) {
  const int B = static_cast<int>(shift.size());
  const auto s = Walk(shift, 0.7, 400, 60, period, seed);
  const SelfAssignment a = Assign(s, config);
  ASSERT_EQ(a.modules, B) << "seed " << seed;
  const AssignmentQuality q = ScoreAssignment(a.label, a.modules, s, B);
  for (int m = 0; m < a.modules; ++m) EXPECT_GE(q.purity[m], 0.9) << "module " << m << " seed " << seed;
  EXPECT_GE(q.ari, 0.8);
  // Each module's majority is a different behaviour.
  std::vector<int> seen(static_cast<std::size_t>(B), 0);
  for (int m : q.majority) ++seen[static_cast<std::size_t>(m)];
  for (int n : seen) EXPECT_EQ(n, 1);
  EXPECT_EQ(static_cast<int>(a.score_by_modules.size()), B + 1) << "the last proposal is refused";
}

TEST_P(EitherCriterion, RecoversThreeBehavioursThatSwitchInsideEpisodes) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) ExpectRecovered({0, 1, 5}, 20, seed, Config());
}

TEST_P(EitherCriterion, RecoversFiveBehaviours) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) ExpectRecovered({0, 1, 2, 4, 5}, 30, seed, Config());
}

TEST_P(EitherCriterion, TheThresholdAndTheCapBindAndModulesComeInStreamOrder) {
  const auto s = Walk({0, 1, 5}, 0.7, 200, 60, 20, 7);
  SelfAssignmentConfig capped = Config();
  capped.max_modules = 2;
  EXPECT_EQ(::mmrl::core::Assign(s, capped).modules, 2);
  SelfAssignmentConfig strict = Config();
  strict.creation_threshold = 1e12;
  const SelfAssignment one = ::mmrl::core::Assign(s, strict);
  EXPECT_EQ(one.modules, 1);
  EXPECT_EQ(one.score_by_modules.size(), 2u);
  const SelfAssignment a = Assign(s);
  EXPECT_EQ(a.label.front(), 0);  // the first step's module is module 0
  for (std::size_t i = 1, top = 0; i < a.label.size(); ++i) {
    EXPECT_LE(static_cast<std::size_t>(a.label[i]), top + 1);
    top = std::max<std::size_t>(top, static_cast<std::size_t>(a.label[i]));
  }
  // The counts are the labels' counts.
  std::uint64_t total = 0;
  for (const auto& c : a.counts) total += c.Total();
  EXPECT_EQ(total, s.Steps());
}

// Runs the blocks backwards on separate threads: the result must not depend on the executor.
class ThreadedBackwards final : public solver::Executor {
 public:
  void For(int n, const std::function<void(int)>& fn) const override {
    std::vector<std::thread> threads;
    for (int i = n - 1; i >= 0; i -= 2) {
      threads.emplace_back([&fn, i] { fn(i); });
      if (i - 1 >= 0) fn(i - 1);
    }
    for (auto& t : threads) t.join();
  }
};

TEST_P(EitherCriterion, TheExecutorDoesNotChangeTheResult) {
  const auto s = Walk({0, 1, 5}, 0.7, 200, 60, 20, 3);
  const SelfAssignment serial = Assign(s);
  const SelfAssignment threaded = AssignModules(s, kCells, kActions, 0.5, Config(), ThreadedBackwards());
  EXPECT_EQ(serial.label, threaded.label);
  EXPECT_EQ(serial.score, threaded.score);
}

TEST(SelfAssignment, TheTrueLabelsGainWhereTheLawsDifferAndLoseWhereTheyDoNot) {
  const auto distinct = Walk({0, 1, 5}, 0.7, 300, 60, 20, 5);
  const SelfAssignmentConfig posterior = On("posterior");
  const TruthGain truth = TruthScoreGain(distinct, kCells, kActions, 0.5, posterior, 3);
  const double gain = truth.score;
  EXPECT_GT(gain, 1000.0);
  EXPECT_GT(truth.evidence, gain) << "the switching prior costs the labelled modules";
  SelfAssignmentConfig high = posterior;
  high.hazard = 0.2;
  const TruthGain other_hazard = TruthScoreGain(distinct, kCells, kActions, 0.5, high, 3);
  EXPECT_EQ(other_hazard.evidence, truth.evidence) << "the evidence does not depend on the hazard";
  EXPECT_NE(other_hazard.score, truth.score);
  const SelfAssignment found = Assign(distinct, posterior);
  // The rule's assignment scores at least about as well as the labels themselves (it may fix a
  // few steps the labels' own laws explain worse).
  EXPECT_GT(found.score - found.score_by_modules.front(), gain - 50.0);
  const auto same = Walk({2, 2, 2}, 0.6, 300, 60, 20, 5);
  EXPECT_LT(TruthScoreGain(same, kCells, kActions, 0.5, posterior, 3).evidence, 0.0)
      << "labels that explain nothing cost their modules";
  EXPECT_EQ(TruthScoreGain(same, kCells, kActions, 0.5, posterior, 1).score, 0.0);
}

TEST(SelfAssignment, HeldOutASplitOfOneBehaviourNeitherGainsNorLoses) {
  // Three labels, one law: on the posterior criterion the labels pay the switching prior on every
  // transition (about -N h and more); held out, the same split predicts as one module does.
  const SelfAssignmentConfig config;  // heldout, every 5th episode, concentration 10
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto same = Walk({2, 2, 2}, 0.6, 300, 60, 20, seed);
    const TruthGain truth = TruthScoreGain(same, kCells, kActions, 0.5, config, 3);
    ASSERT_EQ(truth.heldout_steps, 60u * 60u);
    EXPECT_LT(truth.score, -2500.0) << seed << ": the labels' path prior and their parameters";
    EXPECT_NEAR(truth.heldout, 0.0, 5.0) << seed;
    // Known labels do pay a little: each law is fitted on a third of the data.
    EXPECT_LT(truth.heldout_labelled, 0.0) << seed;
    EXPECT_GT(truth.heldout_labelled, -60.0) << seed;
  }
}

TEST(SelfAssignment, HeldOutTheLabelsGainAboutNTimesTheMutualInformation) {
  // Behaviour b sends x to x + shift[b] with probability 0.7, else uniformly: P_b(y | x) is 0.75
  // at its target, 0.05 elsewhere; the mixture over 3 distinct targets is 0.7 / 3 + 0.05 at each.
  const double target = 0.7 / 3 + 0.05;
  const double mi = 0.75 * std::log(0.75 / target) + 2 * 0.05 * std::log(0.05 / target);
  const auto distinct = Walk({0, 1, 5}, 0.7, 300, 60, 20, 5);
  const TruthGain truth = TruthScoreGain(distinct, kCells, kActions, 0.5, SelfAssignmentConfig{}, 3);
  const double n = static_cast<double>(truth.heldout_steps);
  EXPECT_NEAR(truth.heldout_labelled / n, mi, 0.05 * mi);
  EXPECT_GT(truth.heldout, 0.5 * truth.heldout_labelled) << "the paths summed recover most of it";
  EXPECT_LT(truth.heldout, truth.heldout_labelled) << "not knowing the labels costs something";
  const SelfAssignment found = Assign(distinct);
  EXPECT_EQ(found.criterion, "heldout");
  EXPECT_EQ(found.heldout_transitions, truth.heldout_steps);
  EXPECT_GT(found.score - found.score_by_modules.front(), truth.heldout - 20.0)
      << "the rule's modules predict the held-out episodes about as well as the labels' laws";
}

TEST(StickyHmm, TheForwardLikelihoodSumsThePathsAndIgnoresSplitsOfOneLaw) {
  const LawShape shape{kCells.Contexts(), kActions, kCells.Count()};
  TransitionStream s;
  s.Add(0, 0, 1, 0);
  s.Add(1, 2, 3, 0);
  s.EndEpisode();
  LogLaw p(shape.Size(), std::log(0.1)), q(shape.Size(), std::log(0.2));
  p[shape.Row(0, 0) + 1] = std::log(0.5);
  q[shape.Row(1, 2) + 3] = std::log(0.6);
  // Two modules, hazard 0.25: sum over the four paths of 1/2 x (stay 0.75 | switch 0.25) x emissions.
  const double by_hand = 0.5 * (0.5 * 0.75 * 0.1 + 0.5 * 0.25 * 0.6 + 0.2 * 0.25 * 0.1 + 0.2 * 0.75 * 0.6);
  EXPECT_NEAR(ForwardLogLikelihood(s, {p, q}, shape, 0.25), std::log(by_hand), 1e-12);
  for (int K : {2, 3, 5}) {
    EXPECT_NEAR(ForwardLogLikelihood(s, std::vector<LogLaw>(static_cast<std::size_t>(K), p), shape, 0.02),
                ForwardLogLikelihood(s, {p}, shape, 0.02), 1e-12)
        << K << " copies of one law";
  }
  EXPECT_THROW(ForwardLogLikelihood(s, {LogLaw(3, 0.0)}, shape, 0.02), std::invalid_argument);
  // A module's rows are centred on the pooled law: a row it never saw is the pooled row.
  TransitionCounts a(kCells.Contexts(), kActions, kCells.Count()), b = a;
  a.Add(0, 0, 1, 4);
  b.Add(0, 0, 2, 4);
  const auto laws = CentredLogLaws({a, b}, shape, 0.5, 10.0);
  const double pooled_1 = (4 + 0.5 / 8) / (8 + 0.5);
  EXPECT_NEAR(laws[1][shape.Row(0, 0) + 1], std::log(10 * pooled_1 / 14), 1e-12);
  EXPECT_NEAR(laws[0][shape.Row(0, 0) + 1], std::log((4 + 10 * pooled_1) / 14), 1e-12);
  EXPECT_NEAR(laws[0][shape.Row(3, 1) + 5], std::log(1.0 / 8), 1e-12) << "no data anywhere: uniform";
}

TEST(SelfAssignment, HeldOutNeedsAHeldOutEpisode) {
  const auto s = Walk({0, 1}, 0.7, 4, 30, 10, 1);  // 4 episodes, every 5th held out: none
  EXPECT_THROW(Assign(s), std::invalid_argument);
  SelfAssignmentConfig every4;
  every4.heldout_every = 4;
  EXPECT_NO_THROW(Assign(s, every4));
  EXPECT_NO_THROW(Assign(s, On("posterior")));
  SelfAssignmentConfig bad;
  bad.criterion = "bic";
  EXPECT_THROW(Assign(s, bad), ParameterError);
}

TEST(SelfAssignment, ScoreIsTheEvidenceAndTheSwitchingPrior) {
  // One row (x 0, a 0) over K = 8 cells (kCells.Count()), prior 0.5: counts y0 x2, y1 x1.
  TransitionStream s;
  s.Add(0, 0, 0, 0);
  s.Add(0, 0, 0, 0);
  s.Add(0, 0, 1, 0);
  s.EndEpisode();
  TransitionCounts c(kCells.Contexts(), kActions, kCells.Count());
  c.Add(0, 0, 0, 2);
  c.Add(0, 0, 1, 1);
  const double u = 0.5 / 8;
  const double evidence =
      std::lgamma(0.5) - std::lgamma(3.5) + std::lgamma(2 + u) + std::lgamma(1 + u) - 2 * std::lgamma(u);
  EXPECT_NEAR(AssignmentScore({c}, s, {0, 0, 0}, 1, 0.5, 0.1), evidence, 1e-12);
  // Two modules, labels 0 0 1: module 0 holds y0 x2, module 1 y1 x1; one start, one stay, one switch.
  TransitionCounts c0(kCells.Contexts(), kActions, kCells.Count()), c1 = c0;
  c0.Add(0, 0, 0, 2);
  c1.Add(0, 0, 1, 1);
  const double e0 = std::lgamma(0.5) - std::lgamma(2.5) + std::lgamma(2 + u) - std::lgamma(u);
  const double e1 = std::lgamma(0.5) - std::lgamma(1.5) + std::lgamma(1 + u) - std::lgamma(u);
  EXPECT_NEAR(AssignmentScore({c0, c1}, s, {0, 0, 1}, 2, 0.5, 0.1),
              e0 + e1 - std::log(2.0) + std::log(0.9) + std::log(0.1), 1e-12);
}

std::vector<std::int8_t> Merged(std::vector<std::int8_t> label, int min_segment) {
  detail::MergeShortRuns(label.data(), label.size(), min_segment);
  return label;
}

TEST(SelfAssignment, ShortRunsJoinTheRunBeforeThemOrTheFirstRunTheOneAfter) {
  using L = std::vector<std::int8_t>;
  EXPECT_EQ(Merged({0, 0, 0, 1, 0, 0, 0}, 3), (L{0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(Merged({1, 0, 0, 0, 2, 2, 2}, 3), (L{0, 0, 0, 0, 2, 2, 2})) << "the first run joins the run after it";
  EXPECT_EQ(Merged({0, 0, 0, 1, 2, 2, 2}, 3), (L{0, 0, 0, 0, 2, 2, 2}));
  // Two short runs in a row: the first joins the run before, then the second does.
  EXPECT_EQ(Merged({0, 0, 0, 1, 2, 0, 0, 0}, 3), (L{0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(Merged({0, 1}, 3), (L{1, 1})) << "an episode shorter than the limit still merges its runs";
  EXPECT_EQ(Merged({2, 2}, 3), (L{2, 2})) << "one run is kept";
  EXPECT_EQ(Merged({0, 1, 0, 1}, 1), (L{0, 1, 0, 1})) << "a limit of 1 merges nothing";
  EXPECT_EQ(Merged({0, 0, 1, 1, 0, 0}, 2), (L{0, 0, 1, 1, 0, 0})) << "runs at the limit stay";
}

TEST(SelfAssignment, QualityByHand) {
  TransitionStream s;
  for (int b : {0, 0, 1, 1, 1, 1}) s.Add(0, 0, 0, b);
  s.EndEpisode();
  const AssignmentQuality q = ScoreAssignment({0, 0, 1, 1, 2, 2}, 3, s, 2);
  // pairs within cells 3, within modules 3, within behaviours 1 + 6 = 7, of 15: (3 - 1.4) / (5 - 1.4).
  EXPECT_NEAR(q.ari, 1.6 / 3.6, 1e-12);
  EXPECT_EQ(q.majority, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(q.purity, (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(q.transitions, (std::vector<std::uint64_t>{2, 2, 2}));
  const AssignmentQuality one = ScoreAssignment({0, 0, 0, 0, 0, 0}, 1, s, 2);
  EXPECT_EQ(one.ari, 0.0) << "exactly";
  // One module and one behaviour over many transitions (pairs past 2^53): perfect agreement, exactly.
  TransitionStream big;
  for (int i = 0; i < 200000; ++i) big.Add(0, 0, 0, 0);
  big.EndEpisode();
  EXPECT_EQ(ScoreAssignment(std::vector<std::int8_t>(200000, 0), 1, big, 1).ari, 1.0);
  EXPECT_EQ(ScoreAssignment(std::vector<std::int8_t>(200000, 0), 1, big, 3).ari, 1.0)
      << "behaviours never seen count for nothing";
  EXPECT_NEAR(one.purity_overall, 4.0 / 6.0, 1e-15);
  EXPECT_DOUBLE_EQ(ScoreAssignment({0, 0, 1, 1, 1, 1}, 2, s, 2).ari, 1.0);
  EXPECT_THROW(ScoreAssignment({0, 0}, 1, s, 2), std::invalid_argument);
}

TEST(SelfAssignment, BadInputIsRefused) {
  TransitionStream s;
  s.Add(kCells.Contexts(), 0, 0, 0);  // a context outside the layout
  s.EndEpisode();
  EXPECT_THROW(Assign(s), std::invalid_argument);
  TransitionStream open;
  open.Add(0, 0, 0, 0);  // an episode never closed
  EXPECT_THROW(Assign(open), std::invalid_argument);
  SelfAssignmentConfig bad;
  bad.hazard = 1.0;
  EXPECT_THROW(Assign(TransitionStream{}, bad), ParameterError);
}

TEST(TransitionStream, RoundTripsAndRefusesOtherBytes) {
  const auto s = Walk({0, 1}, 0.7, 5, 7, 3, 1);
  ASSERT_EQ(s.Episodes(), 5);
  const TransitionStream back = TransitionStream::Deserialize(s.Serialize());
  EXPECT_EQ(back.Serialize(), s.Serialize());
  EXPECT_EQ(back.Episodes(), 5);
  EXPECT_EQ(back.Episode(4).size(), 7u);
  EXPECT_EQ(back.Behaviours(), s.Behaviours());
  std::string bytes = s.Serialize();
  EXPECT_THROW(TransitionStream::Deserialize(bytes.substr(0, bytes.size() - 1)), std::invalid_argument);
  EXPECT_THROW(TransitionStream::Deserialize(bytes + "x"), std::invalid_argument);
  EXPECT_THROW(TransitionStream::Deserialize("MMRLEXP1"), std::invalid_argument);
  TransitionStream joined = s;
  joined.Append(back);
  EXPECT_EQ(joined.Episodes(), 10);
  EXPECT_EQ(joined.Steps(), 70u);
  EXPECT_EQ(joined.EpisodeBegin(5), 35u);
}

}  // namespace
}  // namespace mmrl::core
