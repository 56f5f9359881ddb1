// Adaptive budgets: an anytime-valid test of "agent and baseline succeed equally often on this
// learned system", run on the paired trials as they come, so a unit of work can stop once the
// comparison is decided instead of running its whole budget.
//
// The test. Trials t = 1, 2, ... run agent A and baseline B on the same seed. Under H0 (equal
// success probabilities on this learned system) a discordant pair (one succeeds, the other not)
// is A's win with probability 1/2, independently of everything before it (trial seeds are
// independent). Concordant pairs carry no information and leave the statistic unchanged. After
// n discordant pairs of which s are A's wins, the e-process is the Beta(1/2, 1/2) mixture
// likelihood ratio against theta = 1/2:
//     E_n = 2^n B(s + 1/2, n - s + 1/2) / B(1/2, 1/2),
// a nonnegative martingale with E_0 = 1 under H0. By Ville's inequality P(sup_n E_n >= 1/alpha)
// <= alpha: stopping the first time E >= 1/alpha, checked after every block or at any other
// data-dependent time, rejects a true H0 with probability at most alpha (two-sided; the mixture
// is symmetric, so A better and A worse are treated alike). A unit that never reaches 1/alpha
// runs its whole budget; the rule never stops for futility.
//
// What it controls and what it does not: the decision is conditional on one learned system, as
// the trial-level tests of a report are. The e-values of independent learning seeds multiply to
// an e-value for "equal on every learned system" (sequentially, at their stopping times), and
// e-values of many points can be adjusted together by e-BH (false discovery rate under any
// dependence). A rate estimated at a data-dependent stopping time is biased away from the
// baseline; reports say when units stopped. tests/bench/experiment/sequential_test.cpp checks the error
// rate by simulation.
#pragma once

#include "common/records.h"

namespace mmrl::bench {

/// The paired e-process of one (agent, baseline) stream.
class PairedEProcess {
 public:
  /// Adds one paired trial.
  void Add(bool agent_success, bool baseline_success);
  /// log E_n (natural log); 0 before any discordant pair.
  double LogE() const;
  /// exp(LogE()), capped at the largest finite double.
  double E() const;
  /// True once E >= 1/alpha (alpha in (0, 1)).
  bool Decided(double alpha) const;
  long Discordant() const { return agent_wins_ + baseline_wins_; }
  long AgentWins() const { return agent_wins_; }
  long BaselineWins() const { return baseline_wins_; }

 private:
  long agent_wins_ = 0, baseline_wins_ = 0;
};

/// Where a unit of work with an adaptive budget ended: the plain record the store and the reports
/// keep (common/records.h), filled by the runner.
using SequentialStop = records::StopRecord;

}  // namespace mmrl::bench
