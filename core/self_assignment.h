// Self module assignment (the paper's future work; issue 18): modules created and the opponent's
// experience assigned to them from the data alone, without the behaviour labels the supervised
// system is given.
//
// The model (core/sticky_hmm.h): each exploration episode's opponent transitions come from a
// hidden module that switches with a constant hazard h per transition, landing on any other
// module alike; module m emits y with its categorical law P_m(y | x, a). For K modules the rule
// finds a hard assignment z of every transition by Viterbi training (hard EM): fit the laws from
// the assigned counts, Viterbi every episode under them, merge runs shorter than min_segment into
// their neighbour, repeat until no label changes.
//
// Assignments are compared by one of two criteria (`criterion`):
//  - heldout (the default; issue 29): every `heldout_every`th episode is held out. Hard EM fits
//    the others, each module's rows centred on the pooled law with the weight of `concentration`
//    observations, and an assignment scores the held-out episodes' log-likelihood under its laws
//    and the sticky HMM, summed over every module path (the forward algorithm). A split of one
//    behaviour into identical modules predicts as one module does: no gain, no loss, no prior
//    paid. The found laws then label every episode, the held-out ones too.
//  - posterior (issue 18's): the log posterior of the hard path, up to a constant,
//      score(z) = sum_m log p(counts_m)  +  log p(z | K),
//    the Dirichlet-multinomial evidence of each module's counts (the models' estimate with
//    model.prior) plus the switching prior: -log K at each episode start, log(h / (K - 1)) per
//    switch, log(1 - h) per stay. Every K >= 2 pays the path's prior, (N - E)|log(1 - h)| + E log K
//    at least, which one module never pays: a tax on every split of about N h nats.
// Modules are created greedily: start with one (all experience pooled); propose a new module
// seeded with one run of transitions the current modules explain worst (the `candidates` worst
// runs, in turn over the modules), run hard EM with K + 1, and keep the best proposal if it
// raises the score by more than creation_threshold nats; stop when none does or max_modules is
// reached. Everything is deterministic: ties go to the lowest index, and modules are numbered in
// the order the stream first uses them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/params.h"
#include "core/cells.h"
#include "core/experience.h"
#include "core/transition_stream.h"
#include "solver/executor.h"

namespace mmrl::core {

/// The criteria assignments are compared by (SelfAssignmentConfig::criterion).
bool IsKnownAssignmentCriterion(const std::string& name);
std::string KnownAssignmentCriteria();

/// Settings of the self-assignment rule (learn.self.*).
struct SelfAssignmentConfig {
  std::string criterion = "heldout";  ///< heldout | posterior (see the header)
  int heldout_every = 5;              ///< criterion heldout: every this-many-th episode is held out, >= 2
  double concentration = 10.0;  ///< criterion heldout: weight (observations) of the pooled law in a module's rows, > 0
  double creation_threshold = 10.0;  ///< nats a new module must add to the criterion's score, >= 0
  int min_segment = 5;               ///< transitions: shorter runs of one module are merged into a neighbour, >= 1
  int max_modules = 8;               ///< modules at most, in [1, 100]
  double hazard = 0.02;              ///< switching prior per observed transition, in (0, 1)
  int candidates = 6;                ///< proposals tried per new module, >= 1
  int max_iterations = 30;           ///< hard-EM passes per proposal at most, >= 1

  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("criterion", s.criterion,
      Spec("",
           "how assignments are compared: heldout (the held-out episodes' log-likelihood, every module path "
           "summed: a split pays no prior) or posterior (the hard path's Dirichlet evidence + switching prior, "
           "issue 18's: every split pays about N x hazard nats)")
          .OneOf(IsKnownAssignmentCriterion, KnownAssignmentCriteria, "criterion"));
    v("heldout_every", s.heldout_every,
      Spec("episodes", "criterion heldout: episodes e with e % this == this - 1 are held out of the fit and score it")
          .AtLeast(2)
          .AtMost(1000));
    v("concentration", s.concentration,
      Spec("observations", "criterion heldout: each module's rows are centred on the pooled law with this weight")
          .Above(0)
          .AtMost(1e9));
    v("creation_threshold", s.creation_threshold,
      Spec("nats",
           "a new module is created when it raises the criterion's score (held-out log-likelihood, or the log "
           "posterior) by more than this")
          .AtLeast(0));
    v("min_segment", s.min_segment,
      Spec("transitions", "runs of one module shorter than this are merged into the neighbouring run")
          .AtLeast(1)
          .AtMost(100000));
    v("max_modules", s.max_modules, Spec("", "modules created at most").AtLeast(1).AtMost(100));
    v("hazard", s.hazard,
      Spec("per transition", "the switching prior: chance the hidden module changes between two observed transitions")
          .Above(0)
          .Below(1));
    v("candidates", s.candidates,
      Spec("", "proposals (seed runs) tried for each new module; the best is kept").AtLeast(1).AtMost(1000));
    v("max_iterations", s.max_iterations, Spec("", "hard-EM passes per proposal at most").AtLeast(1).AtMost(10000));
  }
};

/// What self assignment found.
struct SelfAssignment {
  std::string criterion;  ///< the criterion `score` is on
  int modules = 1;
  std::vector<std::int8_t> label;         ///< module of every step of the stream, in step order
  std::vector<TransitionCounts> counts;   ///< per module, the opponent counts n(x, a, y)
  double score = 0.0;                     ///< the criterion's score of the assignment (nats)
  std::uint64_t heldout_transitions = 0;  ///< transitions of the held-out episodes (criterion heldout)
  /// The best score reached with 1, 2, ... modules (the last entry's proposal was refused when
  /// it is not the kept one: modules < score_by_modules.size()).
  std::vector<double> score_by_modules;
  int proposals = 0;   ///< hard-EM runs (proposals tried)
  int iterations = 0;  ///< hard-EM passes over all of them
};

/// Runs the rule on `stream` (contexts, actions and cells of `cells`); `prior` is model.prior.
/// Proposals run side by side on `executor` (results do not depend on it). Throws
/// ParameterError for a bad config, std::invalid_argument for steps outside the shape.
SelfAssignment AssignModules(const TransitionStream& stream, const CellLayout& cells, int actions, double prior,
                             const SelfAssignmentConfig& config, const solver::Executor& executor = solver::Serial());

/// The posterior criterion's score of an assignment (see the header): exposed for tests.
double AssignmentScore(const std::vector<TransitionCounts>& counts, const TransitionStream& stream,
                       const std::vector<std::int8_t>& label, int modules, double prior, double hazard);

/// The gain of the true labels over one module (nats): every transition in its behaviour's
/// module, against all of them pooled, on both criteria. Above creation_threshold the data would
/// justify the labelled modules; below it no assignment of the labels' kind is worth its cost
/// (reports only: the rule never reads the labels).
struct TruthGain {
  double score = 0.0;               ///< posterior: evidence + switching prior
  double evidence = 0.0;            ///< posterior: the Dirichlet evidence alone (does not depend on the hazard)
  double heldout = 0.0;             ///< heldout: the labels' laws (fitted on the other episodes), paths summed
  double heldout_labelled = 0.0;    ///< the same laws with the held-out labels known: about N x the mutual information
  std::uint64_t heldout_steps = 0;  ///< N, the held-out transitions
};
TruthGain TruthScoreGain(const TransitionStream& stream, const CellLayout& cells, int actions, double prior,
                         const SelfAssignmentConfig& config, int behaviours);

/// How an assignment agrees with the true behaviours (reports only).
struct AssignmentQuality {
  int modules = 0, behaviours = 0;
  std::vector<std::uint64_t> transitions;  ///< per module
  std::vector<int> majority;               ///< per module, its most frequent behaviour (ties: lowest)
  std::vector<double> purity;              ///< per module, the share of its transitions from its majority behaviour
  double purity_overall = 0.0;             ///< the same over all transitions (weighted by module size)
  double ari = 0.0;                        ///< adjusted Rand index between modules and behaviours over transitions
};

namespace detail {
/// One episode's labels with every run shorter than `min_segment` merged into the run before it
/// (the episode's first run into the run after it), until none is left or the episode is one
/// run (so an episode shorter than `min_segment` ends as one run). Exposed for tests.
void MergeShortRuns(std::int8_t* label, std::size_t n, int min_segment);
}  // namespace detail

/// Purity and ARI of `label` (modules 0..modules-1) against the stream's true behaviours (0..behaviours-1).
AssignmentQuality ScoreAssignment(const std::vector<std::int8_t>& label, int modules, const TransitionStream& stream,
                                  int behaviours);

}  // namespace mmrl::core
