// How much an observed transition says about the opponent's behaviour: the estimator behind
// `mmrl identifiability` (the ceiling any gate built on these models can reach). Pure numerics
// over counts and labelled transitions, so a synthetic process with a closed-form answer checks
// it (tests/core/identifiability_test.cpp); the simulator side is bench/experiment/ceiling.h.
//
// The model class is the gates': per behaviour b a law P_b(y | x, a) of the opponent's next cell
// y given a context x (today the opponent's cell) and the action. The laws are fitted on one set
// of episodes (the "fit" set, far larger than learning uses) and every figure is computed on a
// disjoint "test" set, so each is an honest held-out estimate (a plug-in KL on the fit counts
// would be biased upwards by every sparse row):
//   - KL(i || j) per step = E_i[log P_i(y|x,a) - log P_j(y|x,a)] over test steps of behaviour i;
//   - I(B; Y | X, A) per step = E[log P_b(y|x,a) - log sum_j w_j(x,a) P_j(y|x,a)], w_j(x,a) the
//     fitted share of behaviour j among the fit steps in (x, a);
//   - the Bayes-optimal filter: knows the laws and the redraw times, resets to the uniform prior
//     at each redraw (the draws are independent, so nothing before one helps after it), decides
//     argmax of the posterior (ties share the credit); its accuracy after k transitions since a
//     redraw is the best any gate on these models can reach k steps into a switch period.
// Every estimate carries two standard errors, combined: the test set's (a ratio estimator with
// episodes as the clusters) and the fit set's (the laws are themselves estimates, and a KL
// between estimated laws moves to first order with them: the spread of the estimate over
// disjoint groups of fit episodes, each scoring the same test set, divided by sqrt(groups)).
// A held-out figure from estimated laws is also biased (a noisy filter decides worse; a KL
// between noisy laws moves either way) by a term that shrinks as 1/(fit steps); with G groups,
// each of 1/G of the data, the leading term is removed by extrapolating to infinite fit data:
// mean = (G full - mean of groups) / (G - 1), whose fit variance is the full fit's to first
// order, clamped to the quantity's range (an accuracy to [0, 1], the information to at most
// log B). `raw` keeps what laws fitted on the whole fit set reach.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/experience.h"

namespace mmrl::core {

/// Counts n_b(x, a, y): one law per behaviour, dense over contexts x actions x outcomes.
class BehaviourCounts {
 public:
  BehaviourCounts(int behaviours, int contexts, int actions, int outcomes);
  /// The opponent counts of `experience`, one behaviour per module (the paper's assignment).
  static BehaviourCounts FromExperience(const Experience& experience);

  void Add(int b, int x, int a, int y) { ++n_[Index(b, x, a, y)]; }
  std::uint32_t At(int b, int x, int a, int y) const { return n_[Index(b, x, a, y)]; }
  void Merge(const BehaviourCounts& other);
  std::uint64_t Total() const;

  int Behaviours() const { return behaviours_; }
  int Contexts() const { return contexts_; }
  int Actions() const { return actions_; }
  int Outcomes() const { return outcomes_; }

 private:
  std::size_t Index(int b, int x, int a, int y) const {
    return ((static_cast<std::size_t>(b) * contexts_ + x) * actions_ + a) * outcomes_ + y;
  }
  int behaviours_, contexts_, actions_, outcomes_;
  std::vector<std::uint32_t> n_;
};

/// One observed step of a test episode, in episode order.
struct LabelledStep {
  std::int32_t episode = 0;    ///< test episode index (the cluster for standard errors)
  std::int32_t x = 0;          ///< context before the step
  std::int16_t cell = 0;       ///< the opponent's cell before the step (the context's cell part)
  std::int16_t a = 0;          ///< action
  std::int16_t y = 0;          ///< outcome (next opponent cell)
  std::int16_t behaviour = 0;  ///< behaviour in force during the step
  std::int16_t age = 0;        ///< control steps since the last redraw of the behaviour (0: drawn at this step)
  std::int16_t next_cell = 0;  ///< the opponent's cell after the step
  std::int16_t frames = 1;     ///< control steps the step lasted (> 1 when an action is held until the state changes)
  std::int32_t draw = 0;  ///< which behaviour draw of its episode the step lies in (the filter resets at a new one)
  bool pinned = false;    ///< the opponent was pinned (Observation::opponent_pinned) on every control step of it
};

/// An estimate with its standard error and the number of steps it rests on.
struct Estimate {
  double mean = 0.0;     ///< extrapolated to infinite fit data (with two or more fit groups; else = raw)
  double raw = 0.0;      ///< with the laws fitted on the whole fit set
  double se = 0.0;       ///< sqrt(se_test^2 + se_fit^2)
  double se_test = 0.0;  ///< from the test episodes' spread
  double se_fit = 0.0;   ///< from the fit groups' spread (0 with one group)
  /// The same extrapolation from the two halves of the fit groups instead: 2 full - mean of the
  /// halves. Where the bias shrinks as 1/N, both extrapolations agree (NaN: fewer than 4 groups).
  double check = std::nan("");
  long steps = 0;     ///< test steps behind it
  long episodes = 0;  ///< test episodes behind it (the clusters)
};

/// Everything the estimator reports.
struct Identifiability {
  int behaviours = 0;
  long fit_steps = 0;
  int fit_groups = 1;
  long test_steps = 0;
  long test_episodes = 0;
  std::vector<std::vector<Estimate>> kl;  ///< [i][j]: KL(P_i || P_j) per step, nats (diagonal 0)
  Estimate mutual_information;            ///< I(B; Y | X, A), nats per step
  /// [k]: filter accuracy at a step k control steps after a redraw (the transitions of the draw so
  /// far seen); with decisions held until the state changes, at the decision's first step
  std::vector<Estimate> accuracy_by_age;
  /// [k]: the information the filter holds about the behaviour there, log B + E[log posterior of
  /// the true behaviour] in nats (0 at a redraw, at most log B): I(B; the draw's transitions so
  /// far), estimated; unlike summed per-step informations it is a real information about B
  std::vector<Estimate> information_by_age;
  Estimate accuracy;                    ///< filter accuracy over every test step of age < period, per control step
  Estimate accuracy_unpinned;           ///< the same over the test steps whose opponent was not pinned
  double frames_per_step = 1.0;         ///< mean control steps per test step
  std::vector<double> behaviour_share;  ///< share of test steps under each behaviour
  std::vector<double> change_rate;      ///< share of a behaviour's test steps whose opponent cell changed
  std::vector<double> pinned_share;     ///< share of a behaviour's test steps whose opponent was pinned
};

/// Estimates on `test` (ordered by episode, then step) with the laws of the fit counts, merged
/// over `fit_groups` (disjoint groups of fit episodes; with two or more the fit's standard error
/// is their spread), under a symmetric Dirichlet prior of `prior` per (x, a) row (as the learned
/// models use). `period` caps the ages the filter is scored at (the switch period in steps).
/// std::invalid_argument when a step lies outside the counts' shape, the steps are not in
/// episode order, the groups' shapes differ, there are none, or prior <= 0.
Identifiability EstimateIdentifiability(std::span<const BehaviourCounts> fit_groups, std::span<const LabelledStep> test,
                                        double prior, int period);
/// True when the fit is large enough for the figures to have settled: there were at least four
/// fit groups and, for every KL between behaviours, the mutual information and the accuracy, the
/// extrapolations to infinite fit data from the groups and from the halves agree within two
/// standard errors. When not, the bias does not shrink as 1/N yet (the laws are too sparse for the
/// design) and every figure is a guess: more fit episodes are needed.
bool Settled(const Identifiability& r);
/// The same for one figure: its two extrapolations agree within two standard errors.
bool Settled(const Estimate& e);

/// With one fit set (its standard errors are the test set's only: right for a fixed model).
Identifiability EstimateIdentifiability(const BehaviourCounts& fit, std::span<const LabelledStep> test, double prior,
                                        int period);

/// The mean of per-step values (episode, value), in episode order, with its episode-clustered
/// standard error (the gate's own identification on the same trials, say).
Estimate ClusteredMean(std::span<const std::pair<int, double>> values);

/// Accuracy of the Bayes decision between two behaviours that emit 1 with probability q and
/// 1 - q (q < 1/2) after k draws, ties split: P(Bin(k, 1 - q) > k/2) + P(= k/2) / 2. The
/// closed form the estimator is tested against.
double TwoCoinAccuracy(double q, int k);

}  // namespace mmrl::core
