#include "bench/runner/tbb_executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <random>

#include "solver/factored_mdp.h"
#include "solver/sparse_mdp.h"
#include "solver/value_iteration.h"

namespace mmrl::bench {
namespace {

solver::FactoredMdp RandomModel(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  solver::FactoredMdp m;
  m.nb = m.no = n;
  for (int a = 0; a < 3; ++a) {
    for (auto* list : {&m.Pb, &m.Po}) {
      std::vector<Eigen::Triplet<double>> t;
      for (int r = 0; r < n; ++r) {
        const double w0 = u(rng), w1 = u(rng);
        t.emplace_back(r, r, w0 / (w0 + w1));
        t.emplace_back(r, (r + 1 + a) % n, w1 / (w0 + w1));
      }
      solver::Factor f(n, n);
      f.setFromTriplets(t.begin(), t.end());
      list->push_back(f);
    }
  }
  m.R = Eigen::MatrixXd::NullaryExpr(n * n, 3, [&] { return u(rng) - 0.5; });
  m.terminal.assign(static_cast<std::size_t>(n * n), 0);
  m.terminal[0] = 1;
  return m;
}

// Value iteration on TBB at 1 and 2 threads gives V bit for bit as the serial run (a model of
// several blocks).
template <class Model>
void ExpectTheSameBitsAtAnyThreadCount(const Model& m) {
  ASSERT_GT(m.SweepBlocks(), 2);
  const solver::ValueIterationConfig config{0.95, 1e-9, 10000};
  const auto serial = solver::ValueIteration(m, config);
  for (int threads : {1, 2}) {
    solver::ValueIterationResult r;
    WithThreads(threads, [&] { r = solver::ValueIteration(m, config, TbbExecutor()); });
    EXPECT_EQ(r.iterations, serial.iterations);
    for (int s = 0; s < m.States(); ++s) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(r.V[s]), std::bit_cast<std::uint64_t>(serial.V[s]))
          << threads << " threads, state " << s;
    }
  }
}

TEST(TbbExecutor, RunsEveryIndexOnce) {
  std::vector<std::atomic<int>> seen(1000);
  WithThreads(2, [&] { TbbExecutor().For(1000, [&](int i) { ++seen[static_cast<std::size_t>(i)]; }); });
  for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
}

// Sweep blocks write disjoint states and the residual is a max: the same bits at any thread count.
TEST(TbbExecutor, ValueIterationGivesTheSameBitsAtAnyThreadCount) {
  const solver::FactoredMdp m = RandomModel(70, 3);  // 4900 states: several blocks
  ExpectTheSameBitsAtAnyThreadCount(m);
}

}  // namespace
}  // namespace mmrl::bench

namespace mmrl::bench {
namespace {

// The dense-factor path (the learned modules' one) too gives the same bits at any thread count.
TEST(TbbExecutor, DenseKernelGivesTheSameBitsAtAnyThreadCount) {
  solver::FactoredMdp m = RandomModel(70, 5);
  m.Densify(0.0);
  ASSERT_FALSE(m.Pb_dense.empty());
  const solver::ValueIterationConfig config{0.95, 1e-9, 10000};
  const auto serial = solver::ValueIteration(m, config);
  solver::ValueIterationResult two;
  WithThreads(2, [&] { two = solver::ValueIteration(m, config, TbbExecutor()); });
  ASSERT_EQ(two.iterations, serial.iterations);
  for (int s = 0; s < m.States(); ++s) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(two.V[s]), std::bit_cast<std::uint64_t>(serial.V[s])) << "state " << s;
  }
}

// The explicit form too: blocks sized by stored entries (a small model with dense rows gives
// several), each row summed in a fixed order.
TEST(TbbExecutor, ExplicitFormGivesTheSameBitsAtAnyThreadCount) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  const int S = 600;
  solver::SparseMdp m;
  for (int a = 0; a < 3; ++a) {
    solver::RowBuilder b(S, static_cast<long>(S) * S);
    for (int s = 0; s < S; ++s) {
      std::vector<double> p(static_cast<std::size_t>(S));
      double sum = 0.0;
      for (double& x : p) sum += x = u(rng);
      for (int j = 0; j < S; ++j) b.Add(j, p[static_cast<std::size_t>(j)] / sum);
      b.NextRow();
    }
    m.P.push_back(b.Finish());
  }
  m.R = Eigen::MatrixXd::NullaryExpr(S, 3, [&] { return u(rng) - 0.5; });
  m.terminal.assign(static_cast<std::size_t>(S), 0);
  ExpectTheSameBitsAtAnyThreadCount(m);
}

}  // namespace
}  // namespace mmrl::bench
