// The explicit form's sweep (solver/sparse_mdp.h, compressed rows) against Eigen's row-major
// sparse x dense-vector product over the same arrays and the same blocks of states, alternated in
// one run, and its 2-thread sweep against its 1-thread sweep. Two shapes of model, 9 actions:
//   benchmark: 14,641 states, 49 nonzeros per row (the planner benchmark's medium MDP: 121 x 121
//              cells, 7 x 7 Kronecker rows);
//   learned:   1,156 states, about 1,090 nonzeros per row (a learned module of the paper's
//              experiment: 34 x 34 cells, dense factors; `mmrl export-mdp` of configs/paper.yaml).
// Both sides compute Q(s, a) = R(s, a) + gamma P_a V row by row and then the max over actions and
// the residual, on the blocks SparseMdp::SweepBlocks() gives; Eigen's side is what AI-Toolbox's
// value iteration runs per action. Targets: ours / Eigen >= 1.0 at 1 and at 2 threads, and
// 2 threads / 1 thread >= 1.6 on the learned shape.
#include <benchmark/benchmark.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

#include "bench/micro/ratio_main.h"
#include "bench/runner/tbb_executor.h"
#include "core/rng.h"
#include "solver/sparse_mdp.h"
#include "solver/sweep_max.h"

namespace {

using namespace mmrl;

constexpr int kActions = 9;
constexpr double kGamma = 0.95;

// A random row-stochastic matrix: each row holds `per_row` distinct columns in [0, S).
solver::SparseRows RandomRows(int S, int per_row, core::Rng& rng) {
  solver::RowBuilder b(S, static_cast<long>(S) * per_row);
  for (int s = 0; s < S; ++s) {
    std::vector<int> pick;
    if (per_row * 2 > S) {  // dense-ish: keep each column with probability per_row / S
      for (int j = 0; j < S; ++j) {
        if (rng.Uniform() * S < per_row) pick.push_back(j);
      }
    } else {
      while (static_cast<int>(pick.size()) < per_row) {
        const int j = static_cast<int>(rng.Uniform() * S) % S;
        if (std::find(pick.begin(), pick.end(), j) == pick.end()) pick.push_back(j);
      }
      std::sort(pick.begin(), pick.end());
    }
    std::vector<double> p(pick.size());
    double sum = 0.0;
    for (double& x : p) sum += x = 0.01 + rng.Uniform();
    for (std::size_t k = 0; k < pick.size(); ++k) b.Add(pick[k], p[k] / sum);
    b.NextRow();
  }
  return b.Finish();
}

solver::SparseMdp RandomMdp(int S, int per_row, std::uint64_t seed) {
  core::Rng rng(seed);
  solver::SparseMdp m;
  for (int a = 0; a < kActions; ++a) m.P.push_back(RandomRows(S, per_row, rng));
  m.R = Eigen::MatrixXd::Random(S, kActions) * 0.01;
  m.terminal.assign(static_cast<std::size_t>(S), 0);
  m.Validate();
  return m;
}

using RowSparse = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>>;

struct Case {
  solver::SparseMdp mdp;
  std::vector<RowSparse> eigen;
  Eigen::VectorXd V, next;
  Eigen::MatrixXd Q;
  std::vector<double> residual;
  Case(int S, int per_row)
      : mdp(RandomMdp(S, per_row, 1000 + S)),
        V(Eigen::VectorXd::Random(S)),
        next(S),
        Q(S, kActions),
        residual(static_cast<std::size_t>(mdp.SweepBlocks())) {
    for (const auto& p : mdp.P) {
      eigen.emplace_back(S, S, p.NonZeros(), p.RowPtr(), p.Col(), p.Val());
    }
  }
  // One sweep of ours on `executor`; returns the nonzeros read.
  long Ours(const solver::Executor& executor) {
    executor.For(mdp.SweepBlocks(),
                 [&](int k) { residual[static_cast<std::size_t>(k)] = mdp.SweepBlock(k, kGamma, V, Q, next); });
    benchmark::DoNotOptimize(residual.data());
    return mdp.NonZeros();
  }
  // The same sweep with Eigen's product on each block's rows.
  long Eigen(const solver::Executor& executor) {
    executor.For(mdp.SweepBlocks(), [&](int k) {
      const auto [begin, end] = mdp.BlockRows(k);
      for (int a = 0; a < kActions; ++a) {
        Q.col(a).segment(begin, end - begin).noalias() =
            mdp.R.col(a).segment(begin, end - begin) +
            kGamma * (eigen[static_cast<std::size_t>(a)].middleRows(begin, end - begin) * V);
      }
      residual[static_cast<std::size_t>(k)] = solver::MaxOverActions(Q, V, next, begin, end);
    });
    benchmark::DoNotOptimize(residual.data());
    return mdp.NonZeros();
  }
};

Case& Benchmark() {
  static Case c(14641, 49);
  return c;
}
Case& Learned() {
  static Case c(1156, 1090);
  return c;
}

const solver::Executor& Tbb() {
  static const bench::TbbExecutor tbb;
  return tbb;
}

template <Case& (*Model)(), int Threads>
void BM_Ratio_ExplicitVsEigen(benchmark::State& state) {
  Case& c = Model();
  const solver::Executor& ex = Threads == 1 ? solver::Serial() : Tbb();
  bench::WithThreads(Threads, [&] {
    micro::PairedRatio(
        state, [&] { return c.Ours(ex); }, [&] { return c.Eigen(ex); });
  });
  state.counters["blocks"] = c.mdp.SweepBlocks();
}
BENCHMARK(BM_Ratio_ExplicitVsEigen<Benchmark, 1>)
    ->Name("BM_Ratio_ExplicitVsEigen_Benchmark_1thread")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio_ExplicitVsEigen<Benchmark, 2>)
    ->Name("BM_Ratio_ExplicitVsEigen_Benchmark_2threads")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio_ExplicitVsEigen<Learned, 1>)
    ->Name("BM_Ratio_ExplicitVsEigen_Learned_1thread")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio_ExplicitVsEigen<Learned, 2>)
    ->Name("BM_Ratio_ExplicitVsEigen_Learned_2threads")
    ->Unit(benchmark::kMillisecond);

template <Case& (*Model)()>
void BM_Ratio_TwoThreadsVsOne(benchmark::State& state) {
  Case& c = Model();
  bench::WithThreads(2, [&] {
    micro::PairedRatio(
        state, [&] { return c.Ours(Tbb()); }, [&] { return c.Ours(solver::Serial()); });
  });
}
BENCHMARK(BM_Ratio_TwoThreadsVsOne<Benchmark>)
    ->Name("BM_Ratio_ExplicitTwoThreadsVsOne_Benchmark")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio_TwoThreadsVsOne<Learned>)
    ->Name("BM_Ratio_ExplicitTwoThreadsVsOne_Learned")
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return mmrl::micro::RunWithTargets(
      argc, argv,
      {{"BM_Ratio_ExplicitVsEigen_Benchmark_1thread", "explicit / Eigen, 14,641 states, 1 thread", 1.0},
       {"BM_Ratio_ExplicitVsEigen_Benchmark_2threads", "explicit / Eigen, 14,641 states, 2 threads", 1.0},
       {"BM_Ratio_ExplicitVsEigen_Learned_1thread", "explicit / Eigen, 1,156 learned, 1 thread", 1.0},
       {"BM_Ratio_ExplicitVsEigen_Learned_2threads", "explicit / Eigen, 1,156 learned, 2 threads", 1.0},
       {"BM_Ratio_ExplicitTwoThreadsVsOne_Benchmark", "explicit 2 / 1 threads, 14,641 states", 1.6},
       {"BM_Ratio_ExplicitTwoThreadsVsOne_Learned", "explicit 2 / 1 threads, 1,156 learned", 1.6}});
}
