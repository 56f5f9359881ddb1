// Shared pieces of the learner's model tests: an observation placed by hand, and a factored MDP
// checked against its explicit joint reference (the same rewards, the same solved values, in the
// same number of sweeps).
#pragma once

#include <gtest/gtest.h>

#include "core/agent.h"
#include "solver/factored_mdp.h"
#include "solver/sparse_mdp.h"
#include "solver/value_iteration.h"

namespace mmrl::test {

/// An observation of these cells and heading sector under `behaviour`.
inline core::Observation ObservationAt(int ball, int heading, int opp, int behaviour = 0) {
  core::Observation o;
  o.ball_cell = ball;
  o.opp_cell = opp;
  o.heading = heading;
  o.true_behaviour = behaviour;
  return o;
}

/// The factored form plans as its explicit reference: R within 1e-14, Q within 1e-12 after value
/// iteration to 1e-12 at discount 0.95, and the same number of sweeps.
inline void ExpectPlansAsTheJointReference(const solver::FactoredMdp& factored, const solver::SparseMdp& joint) {
  EXPECT_LT((factored.R - joint.R).cwiseAbs().maxCoeff(), 1e-14);
  const solver::ValueIterationConfig config{0.95, 1e-12, 5000};
  const auto rf = solver::ValueIteration(factored, config);
  const auto rj = solver::ValueIteration(joint, config);
  EXPECT_LT((rf.Q - rj.Q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(rf.iterations, rj.iterations);
}

}  // namespace mmrl::test
