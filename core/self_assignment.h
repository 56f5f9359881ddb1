// Self module assignment (the paper's future work; issue 18): modules created and the opponent's
// experience assigned to them from the data alone, without the behaviour labels the supervised
// system is given.
//
// The model: each exploration episode's opponent transitions come from a hidden module that
// switches with a constant hazard h per transition (a sticky HMM, the switching prior), landing on
// any other module alike; module m emits y with its categorical law P_m(y | x, a). For K modules
// the rule finds a hard assignment z of every transition by Viterbi training (hard EM): fit the
// laws from the assigned counts (the same Dirichlet estimate as the models, model.prior), Viterbi
// every episode under them, merge runs shorter than min_segment into their neighbour, repeat until
// no label changes. An assignment is scored by its log posterior up to a constant,
//   score(z) = sum_m log p(counts_m)  +  log p(z | K),
// the first the Dirichlet-multinomial evidence of each module's counts (parameters integrated
// out, so a module that only fits noise pays for its parameters), the second the switching
// prior: -log K at each episode start, log(h / (K - 1)) per switch, log(1 - h) per stay.
// Modules are created greedily: start with one (all experience pooled); propose a new module
// seeded with one run of transitions the current modules explain worst (the `candidates` worst
// runs, in turn over the modules), run hard EM with K + 1, and keep the best proposal if it
// raises the score by more than creation_threshold nats (a log Bayes factor); stop when none
// does or max_modules is reached. Everything is deterministic: ties go to the lowest index, and
// modules are numbered in the order the stream first uses them.
#pragma once

#include <cstdint>
#include <vector>

#include "common/params.h"
#include "core/cells.h"
#include "core/experience.h"
#include "core/transition_stream.h"
#include "solver/executor.h"

namespace mmrl::core {

/// Settings of the self-assignment rule (learn.self.*).
struct SelfAssignmentConfig {
  double creation_threshold = 10.0;  ///< nats a new module must add to the score (log Bayes factor), >= 0
  int min_segment = 5;               ///< transitions: shorter runs of one module are merged into a neighbour, >= 1
  int max_modules = 8;               ///< modules at most, in [1, 100]
  double hazard = 0.02;              ///< switching prior per observed transition, in (0, 1)
  int candidates = 6;                ///< proposals tried per new module, >= 1
  int max_iterations = 30;           ///< hard-EM passes per proposal at most, >= 1

  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("creation_threshold", s.creation_threshold,
      Spec("nats",
           "a new module is created when it raises the assignment's log posterior (Dirichlet evidence of "
           "each module's counts + the switching prior) by more than this: a log Bayes factor")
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
  int modules = 1;
  std::vector<std::int8_t> label;        ///< module of every step of the stream, in step order
  std::vector<TransitionCounts> counts;  ///< per module, the opponent counts n(x, a, y)
  double score = 0.0;                    ///< log posterior of the assignment (nats, up to a constant)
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

/// The score of an assignment (see the header): exposed for tests.
double AssignmentScore(const std::vector<TransitionCounts>& counts, const TransitionStream& stream,
                       const std::vector<std::int8_t>& label, int modules, double prior, double hazard);

/// The score gain of the true labels over one module (nats): score of assigning every transition
/// to its behaviour's module, minus that of pooling them all, on the rule's own criterion. Above
/// creation_threshold the data would justify the labelled modules; below it no assignment of the
/// labels' kind is worth its cost (reports only: the rule never reads the labels).
struct TruthGain {
  double score = 0.0;     ///< the whole criterion: evidence + switching prior
  double evidence = 0.0;  ///< the Dirichlet evidence alone (does not depend on the hazard)
};
TruthGain TruthScoreGain(const TransitionStream& stream, const CellLayout& cells, int actions, double prior,
                         double hazard, int behaviours);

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
