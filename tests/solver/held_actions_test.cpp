// Decisions at state changes (solver/held_actions.h): the closed-form held backup against an
// independent reference, a plain MDP whose states also count the steps the action has been held,
// solved by value iteration; one step of holding is the per-step MDP bit for bit; the factored and
// explicit forms agree; and bad coefficients are refused.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "core/rng.h"
#include "solver/factored_mdp.h"
#include "solver/policy_iteration.h"
#include "solver/value_iteration.h"

namespace mmrl::solver {
namespace {

// A random row-stochastic n x n factor whose diagonal is heavy (states mostly stay, as camera
// cells do at 33 ms), so holds last several steps.
Factor RandomFactor(int n, core::Rng& rng, double stay) {
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d(i, j) = rng.Uniform() < 0.6 ? rng.Uniform() : 0.0;
    d(i, i) = 0.0;
    if (d.row(i).sum() == 0.0) d(i, (i + 1) % n) = 1.0;
    d.row(i) *= (1.0 - stay) / d.row(i).sum();
    d(i, i) = stay;
  }
  return d.sparseView();
}

// nb ball cells (the last one terminal: caught), nc headings (1: two factors), no opponent cells.
FactoredMdp RandomModel(int nb, int nc, int no, int actions, std::uint64_t seed) {
  core::Rng rng(seed);
  FactoredMdp m;
  m.nb = nb;
  m.nc = nc;
  m.no = no;
  for (int a = 0; a < actions; ++a) {
    m.Pb.push_back(RandomFactor(nb, rng, 0.5 + 0.1 * a));
    if (nc > 1) m.Pc.push_back(RandomFactor(nc, rng, 0.7));
    for (int h = 0; h < nc; ++h) m.Po.push_back(RandomFactor(no, rng, 0.6 + 0.05 * h));
  }
  m.R = Eigen::MatrixXd::Zero(m.States(), actions);
  m.terminal.assign(static_cast<std::size_t>(m.States()), 0);
  for (int s = 0; s < m.States(); ++s) {
    const int b = s / (nc * no);
    m.terminal[static_cast<std::size_t>(s)] = b == nb - 1;
    for (int a = 0; a < actions; ++a) m.R(s, a) = m.terminal[static_cast<std::size_t>(s)] ? 0.0 : rng.Uniform() - 0.3;
  }
  if (nc > 1) m.Densify();
  return m;
}

Eigen::MatrixXd Dense(const SparseRows& p) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(p.Size(), p.Size());
  for (int s = 0; s < p.Size(); ++s) {
    for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) d(s, p.Col()[k]) = p.Val()[k];
  }
  return d;
}

// The reference: holding nodes (s, a, k), k steps held so far. From (s, a, k) one step of P_a
// collects R(s, a) and leads to s' != s (decide there: V(s')), or stays: to (s, a, k + 1) while
// k + 1 < cap, else decide again in s. V(s) = max_a H(s, a, 0). Plain value iteration to 1e-14.
Eigen::MatrixXd ReferenceQ(const SparseMdp& mdp, double gamma, int cap) {
  const int S = mdp.States(), A = mdp.Actions();
  std::vector<Eigen::MatrixXd> P;
  for (int a = 0; a < A; ++a) P.push_back(Dense(mdp.P[static_cast<std::size_t>(a)]));
  std::vector<Eigen::MatrixXd> H(static_cast<std::size_t>(cap), Eigen::MatrixXd::Zero(S, A));
  Eigen::VectorXd V = Eigen::VectorXd::Zero(S);
  for (int iteration = 0; iteration < 100000; ++iteration) {
    std::vector<Eigen::MatrixXd> next = H;
    for (int k = 0; k < cap; ++k) {
      for (int s = 0; s < S; ++s) {
        if (mdp.terminal[static_cast<std::size_t>(s)]) continue;
        for (int a = 0; a < A; ++a) {
          double future = 0.0;
          for (int s1 = 0; s1 < S; ++s1) {
            const double p = P[static_cast<std::size_t>(a)](s, s1);
            if (p == 0.0) continue;
            const double after = s1 != s ? V(s1) : (k + 1 < cap ? H[static_cast<std::size_t>(k + 1)](s, a) : V(s));
            future += p * after;
          }
          next[static_cast<std::size_t>(k)](s, a) = mdp.R(s, a) + gamma * future;
        }
      }
    }
    Eigen::VectorXd V1 = next[0].rowwise().maxCoeff();
    double change = (V1 - V).cwiseAbs().maxCoeff();
    for (int k = 0; k < cap; ++k)
      change =
          std::max(change, (next[static_cast<std::size_t>(k)] - H[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff());
    H = std::move(next);
    V = V1;
    if (change < 1e-14) break;
  }
  return H[0];
}

TEST(HeldActions, ValueIterationEqualsAnMdpThatCountsTheStepsHeld) {
  for (const int nc : {1, 2}) {
    FactoredMdp m = RandomModel(3, nc, 3, 2, 11 + nc);
    const double gamma = 0.9;
    const int cap = 4;
    m.held = MakeHeldActions(m.StayProbabilities(), gamma, cap);
    const ValueIterationResult held = ValueIteration(m, {gamma, 1e-13, 100000});
    ASSERT_TRUE(held.converged);
    const Eigen::MatrixXd ref = ReferenceQ(ToExplicit(m), gamma, cap);
    EXPECT_LT((held.Q - ref).cwiseAbs().maxCoeff(), 1e-10) << "headings " << nc;
    // Holding changes the plan's values (else the test could not tell the two apart).
    FactoredMdp per_step = m;
    per_step.held = {};
    EXPECT_GT((ValueIteration(per_step, {gamma, 1e-13, 100000}).Q - ref).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(HeldActions, OneStepOfHoldingIsThePerStepMdpAndTheFormsAgree) {
  FactoredMdp m = RandomModel(4, 2, 3, 3, 5);
  const ValueIterationConfig config{0.95, 1e-10, 5000};
  const ValueIterationResult plain = ValueIteration(m, config);
  m.held = MakeHeldActions(m.StayProbabilities(), 0.95, 1);
  const ValueIterationResult one = ValueIteration(m, config);
  EXPECT_EQ(plain.iterations, one.iterations);
  EXPECT_LT((plain.Q - one.Q).cwiseAbs().maxCoeff(), 1e-13);

  m.held = MakeHeldActions(m.StayProbabilities(), 0.95, 30);
  const SparseMdp joint = ToExplicit(m);  // carries the held coefficients
  ASSERT_TRUE(joint.held.Active());
  EXPECT_LT((joint.StayProbabilities() - m.StayProbabilities()).cwiseAbs().maxCoeff(), 1e-15);
  const ValueIterationResult f = ValueIteration(m, config), j = ValueIteration(joint, config);
  EXPECT_LT((f.Q - j.Q).cwiseAbs().maxCoeff(), 1e-10);
  // Still a gamma-contraction: the bound the solver reports holds against a tight solve.
  const ValueIterationResult tight = ValueIteration(m, {0.95, 1e-13, 100000});
  EXPECT_LE((f.V - tight.V).cwiseAbs().maxCoeff(), f.error_bound + 1e-12);
}

TEST(HeldActions, BadCoefficientsAndSolversAreRefused) {
  EXPECT_THROW(MakeHeldActions(Eigen::MatrixXd::Constant(2, 2, 0.5), 0.9, 0), std::invalid_argument);
  EXPECT_THROW(MakeHeldActions(Eigen::MatrixXd::Constant(2, 2, 0.5), 1.0, 3), std::invalid_argument);
  EXPECT_THROW(MakeHeldActions(Eigen::MatrixXd::Constant(2, 2, 1.5), 0.9, 3), std::invalid_argument);
  FactoredMdp m = RandomModel(3, 1, 3, 2, 3);
  m.held = MakeHeldActions(m.StayProbabilities(), 0.9, 5);
  EXPECT_THROW(ValueIteration(m, {0.8, 1e-8, 100}), std::invalid_argument);  // made for another gamma
  EXPECT_THROW(PolicyIteration(m, {0.9, 1e-8, 100}), std::invalid_argument);
  m.held.scale.resize(1, 1);
  EXPECT_THROW(m.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::solver
