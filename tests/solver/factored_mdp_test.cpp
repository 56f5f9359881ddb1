#include "solver/factored_mdp.h"

#include <gtest/gtest.h>

#include <random>

#include "solver/dense_reference.h"
#include "solver/value_iteration.h"

namespace mmrl::solver {
namespace {

// A random row-stochastic n x n factor with `k` entries per row (seeded; printed on failure).
Factor RandomFactor(int n, int k, std::mt19937_64& rng) {
  std::vector<Eigen::Triplet<double>> t;
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (int r = 0; r < n; ++r) {
    double sum = 0;
    std::vector<double> w(static_cast<std::size_t>(k));
    for (auto& x : w) sum += x = u(rng);
    for (int j = 0; j < k; ++j) t.emplace_back(r, (r + 2 * j) % n, w[static_cast<std::size_t>(j)] / sum);
  }
  Factor f(n, n);
  f.setFromTriplets(t.begin(), t.end());
  return f;
}

FactoredMdp RandomFactored(int nb, int no, int A, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FactoredMdp m;
  m.nb = nb;
  m.no = no;
  for (int a = 0; a < A; ++a) {
    m.Pb.push_back(RandomFactor(nb, 3, rng));
    m.Po.push_back(RandomFactor(no, 2, rng));
  }
  m.R.resize(nb * no, A);
  for (int s = 0; s < nb * no; ++s) {
    for (int a = 0; a < A; ++a) m.R(s, a) = u(rng);
  }
  m.terminal.assign(static_cast<std::size_t>(nb * no), 0);
  for (int s = 0; s < nb * no; s += 7) m.terminal[static_cast<std::size_t>(s)] = 1;
  return m;
}

// The same model with every joint matrix kron(Pb_a, Po_a) written out.
SparseMdp Explicit(const FactoredMdp& f) {
  SparseMdp m;
  const Eigen::MatrixXd R = f.R;
  for (int a = 0; a < f.Actions(); ++a) {
    const Eigen::MatrixXd pb(f.Pb[a]), po(f.Po[a]);
    RowBuilder rows(f.States());
    for (int b = 0; b < f.nb; ++b) {
      for (int o = 0; o < f.no; ++o) {
        for (int b1 = 0; b1 < f.nb; ++b1) {
          for (int o1 = 0; o1 < f.no; ++o1) {
            if (pb(b, b1) * po(o, o1) != 0.0) rows.Add(b1 * f.no + o1, pb(b, b1) * po(o, o1));
          }
        }
        rows.NextRow();
      }
    }
    m.P.push_back(rows.Finish());
  }
  m.R = R;
  m.terminal = f.terminal;
  return m;
}

TEST(FactoredMdp, EqualsTheExplicitAndDenseFormsOnRandomModels) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const FactoredMdp f = RandomFactored(6, 5, 4, seed);
    const SparseMdp e = Explicit(f);
    EXPECT_EQ(ToExplicit(f).NonZeros(), e.NonZeros()) << "seed " << seed;
    const ValueIterationConfig config{0.9, 1e-13, 10000};
    const auto rf = ValueIteration(f, config);
    const auto re = ValueIteration(e, config);
    EXPECT_LT((ValueIteration(ToExplicit(f), config).V - re.V).cwiseAbs().maxCoeff(), 1e-14) << "seed " << seed;
    const auto rd = DenseValueIteration(ToDense(e), config);
    ASSERT_TRUE(rf.converged) << "seed " << seed;
    EXPECT_LT((rf.V - re.V).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    EXPECT_LT((rf.Q - re.Q).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    EXPECT_LT((rf.V - rd.V).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    EXPECT_EQ(rf.iterations, re.iterations) << "seed " << seed;
    for (int s = 0; s < f.States(); ++s) {
      if (f.terminal[static_cast<std::size_t>(s)]) EXPECT_EQ(rf.V[s], 0.0);
    }
  }
}

TEST(FactoredMdp, OneBackupByHand) {
  // nb = 2, no = 1: the ball factor alone moves; Pb = [[0.5, 0.5], [0, 1]], gamma = 1, R = 0.
  FactoredMdp f;
  f.nb = 2;
  f.no = 1;
  Factor pb(2, 2), po(1, 1);
  pb.insert(0, 0) = 0.5;
  pb.insert(0, 1) = 0.5;
  pb.insert(1, 1) = 1.0;
  po.insert(0, 0) = 1.0;
  f.Pb.push_back(pb);
  f.Po.push_back(po);
  f.R = Eigen::MatrixXd::Zero(2, 1);
  f.terminal = {0, 0};
  Eigen::VectorXd V(2);
  V << 2.0, 4.0;
  Eigen::MatrixXd Q(2, 1);
  Backup(f, 1.0, V, Q);
  EXPECT_DOUBLE_EQ(Q(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(Q(1, 0), 4.0);
}

TEST(FactoredMdp, RefusesInconsistentSizes) {
  FactoredMdp f = RandomFactored(3, 2, 2, 9);
  f.R.resize(5, 2);
  EXPECT_THROW(f.Validate(), std::invalid_argument);
  f = RandomFactored(3, 2, 2, 9);
  f.Po.pop_back();
  EXPECT_THROW(f.Validate(), std::invalid_argument);
  f = RandomFactored(3, 2, 2, 9);
  f.Pb[1] = Factor(2, 2);
  EXPECT_THROW(f.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::solver

#include "solver/policy_iteration.h"

namespace mmrl::solver {
namespace {

TEST(PolicyIteration, AgreesWithValueIterationOnBothForms) {
  for (std::uint64_t seed : {4u, 5u}) {
    const FactoredMdp f = RandomFactored(7, 6, 3, seed);
    const SparseMdp e = Explicit(f);
    const ValueIterationConfig config{0.95, 1e-12, 10000};
    const auto vi = ValueIteration(f, config);
    const auto pf = PolicyIteration(f, config);
    const auto pe = PolicyIteration(e, config);
    ASSERT_TRUE(pf.converged && pe.converged) << "seed " << seed;
    EXPECT_LT((pf.V - vi.V).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_LT((pe.V - pf.V).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    EXPECT_LT(pf.iterations, 20) << "policy iteration should need few improvements";
    EXPECT_LT(pf.sweeps, vi.sweeps / 5);
    EXPECT_LE(pf.residual, 1e-10);
  }
}

TEST(ValueIteration, ReportsTheBoundItsResidualImplies) {
  const FactoredMdp f = RandomFactored(5, 4, 2, 8);
  const ValueIterationConfig config{0.9, 1e-6, 10000};
  const auto vi = ValueIteration(f, config);
  const auto exact = PolicyIteration(f, {0.9, 1e-12, 100});
  EXPECT_DOUBLE_EQ(vi.error_bound, 0.9 * vi.residual / 0.1);
  EXPECT_LE((vi.V - exact.V).cwiseAbs().maxCoeff(), vi.error_bound + 1e-12) << "the bound must hold";
  EXPECT_LT(vi.residual, 1e-6);
}

}  // namespace
}  // namespace mmrl::solver

#include "solver/cholmod_mdp.h"

namespace mmrl::solver {
namespace {

// SuiteSparse's own product sweeps the explicit form to the same values as our CSR loop.
TEST(CholmodMdp, SweepsAsTheCsrLoopDoes) {
  const FactoredMdp f = RandomFactored(9, 8, 3, 21);
  const SparseMdp e = Explicit(f);
  const CholmodMdp c(e);
  const ValueIterationConfig config{0.95, 1e-12, 10000};
  const auto rc = ValueIteration(c, config), re = ValueIteration(e, config);
  EXPECT_EQ(rc.iterations, re.iterations);
  EXPECT_LT((rc.V - re.V).cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
}  // namespace mmrl::solver

namespace mmrl::solver {
namespace {

// Dense copies of the factors take the blocked dense product path: the same values.
TEST(FactoredMdp, DenseAndSparseKernelsAgree) {
  FactoredMdp sparse = RandomFactored(40, 37, 3, 31);  // several blocks of ball rows
  FactoredMdp dense = sparse;
  dense.Densify(0.0);
  ASSERT_FALSE(dense.Pb_dense.empty());
  sparse.Densify(0.99);  // far too sparse: stays on the sparse kernel
  ASSERT_TRUE(sparse.Pb_dense.empty());
  const ValueIterationConfig config{0.95, 1e-12, 10000};
  const auto rd = ValueIteration(dense, config), rs = ValueIteration(sparse, config);
  EXPECT_LT((rd.V - rs.V).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(rd.iterations, rs.iterations);
}

}  // namespace
}  // namespace mmrl::solver

#include <bit>

#include "solver/simd.h"

namespace mmrl::solver {
namespace {

// Blocks of ball rows: at most 1024 states each, at least two, of equal size. A learned module
// (34 x 34 cells) is two blocks of 17 ball rows (it was 30 + 4, which left a second thread idle);
// large models keep their blocks of up to 1024 states.
TEST(FactoredMdp, SplitsSweepsIntoAtLeastTwoEqualBlocks) {
  const auto blocks = [](int nb, int no) {
    FactoredMdp m;
    m.nb = nb;
    m.no = no;
    return m.SweepBlocks();
  };
  EXPECT_EQ(blocks(34, 34), 2);
  EXPECT_EQ(blocks(41, 41), 2);     // 21 + 20 rows (was 24 + 17)
  EXPECT_EQ(blocks(130, 130), 19);  // 7 rows of 130 states each, as before
  EXPECT_EQ(blocks(241, 241), 61);
  EXPECT_EQ(blocks(1, 5), 1);
}

// The AVX2 and baseline kernels round alike (no fused multiply-add): the same bits.
TEST(FactoredMdp, Avx2AndBaselineKernelsGiveTheSameBits) {
  const FactoredMdp f = RandomFactored(61, 53, 3, 41);
  const ValueIterationConfig config{0.95, 1e-10, 10000};
  AllowAvx2(false);
  const auto base = ValueIteration(f, config);
  AllowAvx2(true);
  const auto fast = ValueIteration(f, config);
  ASSERT_EQ(base.iterations, fast.iterations);
  for (int s = 0; s < f.States(); ++s) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(base.V[s]), std::bit_cast<std::uint64_t>(fast.V[s])) << "state " << s;
  }
  if (!UsingAvx2()) GTEST_SKIP() << "this CPU has no AVX2: only the baseline kernel ran";
}

}  // namespace
}  // namespace mmrl::solver

namespace mmrl::solver {
namespace {

// A warm start from a solved nearby model needs far fewer sweeps to the same bound.
TEST(ValueIteration, WarmStartFromANearbySolutionConvergesFaster) {
  FactoredMdp f = RandomFactored(12, 10, 3, 51);
  const ValueIterationConfig config{0.95, 1e-9, 10000};
  const auto cold = ValueIteration(f, config);
  f.R *= 1.01;  // the model moves a little
  const auto again = ValueIteration(f, config);
  const auto warm = ValueIteration(f, config, Serial(), cold.V);
  EXPECT_LT(warm.sweeps, again.sweeps);
  EXPECT_LT((warm.V - again.V).cwiseAbs().maxCoeff(), 2 * warm.error_bound + 2 * again.error_bound);
  EXPECT_THROW(ValueIteration(f, config, Serial(), Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::solver

namespace mmrl::solver {
namespace {

// The sparse kernel's loops (16 columns in registers, four ball rows side by side, tails of each)
// must round every number as the plain loops do: T = Pb W, then U = T Po^T, each sum from 0 in
// the factors' column order, then Q = R + gamma U (0 at terminals). 53 opponent cells = 3 x 16
// + 4 + 1 reach both column tails; 61, 42 and 23 ball rows make blocks of 16/16/16/13, 14/14/14
// and 12/11 rows: row tails of 1, 2 and 3 beside the groups of four.
TEST(FactoredMdp, SparseKernelRoundsAsThePlainLoops) {
  for (const int nb : {61, 42, 23}) {
    FactoredMdp f = RandomFactored(nb, 53, 3, 43);
    for (int a = 0; a < f.Actions(); ++a) {  // rows of up to 9 terms, as the benchmark's
      std::mt19937_64 rng(77 + a);
      f.Pb[a] = RandomFactor(f.nb, 9, rng);
      f.Po[a] = RandomFactor(f.no, 7, rng);
    }
    ASSERT_GT(f.SweepBlocks(), 1);
    Eigen::VectorXd V(f.States());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int s = 0; s < f.States(); ++s) V[s] = f.terminal[static_cast<std::size_t>(s)] ? 0.0 : u(rng);
    const double gamma = 0.95;
    for (const bool avx2 : {false, true}) {
      AllowAvx2(avx2);
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(f.States(), f.Actions());
      Backup(f, gamma, V, Q);
      for (int a = 0; a < f.Actions(); ++a) {
        const Factor &pb = f.Pb[a], &po = f.Po[a];
        std::vector<double> t(static_cast<std::size_t>(f.no));
        for (int b = 0; b < f.nb; ++b) {
          for (int o = 0; o < f.no; ++o) {
            double acc = 0.0;
            for (Factor::InnerIterator it(pb, b); it; ++it) acc += it.value() * V[it.col() * f.no + o];
            t[static_cast<std::size_t>(o)] = acc;
          }
          for (int o = 0; o < f.no; ++o) {
            double acc = 0.0;
            for (Factor::InnerIterator it(po, o); it; ++it) acc += it.value() * t[static_cast<std::size_t>(it.col())];
            const int s = b * f.no + o;
            const double want = f.terminal[static_cast<std::size_t>(s)] ? 0.0 : f.R(s, a) + gamma * acc;
            ASSERT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(Q(s, a)))
                << "nb " << nb << " avx2 " << avx2 << " action " << a << " state " << s;
          }
        }
      }
    }
    AllowAvx2(true);
  }
}

}  // namespace
}  // namespace mmrl::solver
