// The three-factor sweep (heading factor, camera.heading_sectors > 1) against the two-factor sweep
// of the same cells, measured alternately in one run: per state, the heading factor should cost
// what the paper's model costs (its extra work per state is H multiply-adds beside 2 K), so the
// target is a states-per-second ratio near 1. Models are random dense factors the size of a
// 16 x 8 camera (130 cells per object), 9 actions, 8 heading sectors. Also the held sweep
// (decisions at state changes, solver/held_actions.h) against the per-step one of the same model:
// two multiply-adds per (s, a) beside the products, so the target is a ratio near 1. And the
// factored sweep on 2 threads against 1, on a learned module's size and on the 16 x 8 camera's. And
// the dense kernel against Eigen's product on the sweep's products.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "bench/micro/ratio_main.h"
#include "bench/runner/tbb_executor.h"
#include "core/rng.h"
#include "solver/dense_kernel.h"
#include "solver/executor.h"
#include "solver/factored_mdp.h"
#include "solver/held_actions.h"

namespace {

using namespace mmrl;

constexpr int kCells = 130, kActions = 9, kHeadings = 8;

solver::Factor RandomStochastic(int n, core::Rng& rng) {
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += d(i, j) = 0.01 + rng.Uniform();
    d.row(i) /= sum;
  }
  return d.sparseView().eval();
}

solver::FactoredMdp RandomMdp(int headings, std::uint64_t seed, int cells = kCells) {
  core::Rng rng(seed);
  solver::FactoredMdp m;
  m.nb = m.no = cells;
  m.nc = headings;
  for (int a = 0; a < kActions; ++a) {
    m.Pb.push_back(RandomStochastic(cells, rng));
    for (int h = 0; h < headings; ++h) m.Po.push_back(RandomStochastic(cells, rng));
    if (headings > 1) m.Pc.push_back(RandomStochastic(headings, rng));
  }
  for (auto& f : m.Pb) f.makeCompressed();
  for (auto& f : m.Po) f.makeCompressed();
  for (auto& f : m.Pc) f.makeCompressed();
  m.R = Eigen::MatrixXd::Random(m.States(), kActions) * 0.01;
  m.terminal.assign(static_cast<std::size_t>(m.States()), 0);
  m.Densify();
  m.Validate();
  return m;
}

// One synchronous sweep (on one thread unless an executor is given); returns the states swept.
long Sweep(const solver::FactoredMdp& m, const Eigen::VectorXd& V, Eigen::MatrixXd& Q, Eigen::VectorXd& next,
           const solver::Executor& executor = solver::Serial()) {
  std::vector<double> residual(static_cast<std::size_t>(m.SweepBlocks()));
  executor.For(m.SweepBlocks(),
               [&](int b) { residual[static_cast<std::size_t>(b)] = m.SweepBlock(b, 0.99, V, Q, next); });
  benchmark::DoNotOptimize(residual.data());
  return m.States();
}

struct Case {
  solver::FactoredMdp mdp;
  Eigen::VectorXd V, next;
  Eigen::MatrixXd Q;
  explicit Case(int headings, bool held = false, int cells = kCells)
      : mdp(RandomMdp(headings, 17 + headings, cells)),
        V(Eigen::VectorXd::Random(mdp.States())),
        next(mdp.States()),
        Q(mdp.States(), kActions) {
    if (held) mdp.held = solver::MakeHeldActions(mdp.StayProbabilities(), 0.99, 30);
  }
  long Run(const solver::Executor& executor = solver::Serial()) { return Sweep(mdp, V, Q, next, executor); }
};

void BM_HeadedSweep(benchmark::State& state) {
  Case c(kHeadings);
  for (auto _ : state) c.Run();
  state.counters["states"] = c.mdp.States();
}
BENCHMARK(BM_HeadedSweep)->Unit(benchmark::kMillisecond);

void BM_TwoFactorSweep(benchmark::State& state) {
  Case c(1);
  for (auto _ : state) c.Run();
  state.counters["states"] = c.mdp.States();
}
BENCHMARK(BM_TwoFactorSweep)->Unit(benchmark::kMillisecond);

// States per second of the three-factor sweep (candidate) against the two-factor sweep (baseline).
void BM_Ratio_HeadedVsTwoFactorPerState(benchmark::State& state) {
  Case headed(kHeadings), plain(1);
  micro::PairedRatio(
      state, [&] { return headed.Run(); }, [&] { return plain.Run(); });
}
BENCHMARK(BM_Ratio_HeadedVsTwoFactorPerState)->Unit(benchmark::kMillisecond);

// States per second of the held sweep (candidate) against the per-step sweep (baseline), both
// two-factor and three-factor.
void BM_Ratio_HeldVsPerStepTwoFactor(benchmark::State& state) {
  Case held(1, true), plain(1);
  micro::PairedRatio(
      state, [&] { return held.Run(); }, [&] { return plain.Run(); });
}
BENCHMARK(BM_Ratio_HeldVsPerStepTwoFactor)->Unit(benchmark::kMillisecond);

void BM_Ratio_HeldVsPerStepHeaded(benchmark::State& state) {
  Case held(kHeadings, true), plain(kHeadings);
  micro::PairedRatio(
      state, [&] { return held.Run(); }, [&] { return plain.Run(); });
}
BENCHMARK(BM_Ratio_HeldVsPerStepHeaded)->Unit(benchmark::kMillisecond);

// The factored sweep on 2 threads (candidate) against 1 (baseline), on a learned module's size
// (34 x 34 cells: 1,156 states, dense factors) and on the 16 x 8 camera's (130 x 130 cells).
void BM_Ratio_FactoredTwoThreadsVsOneLearned(benchmark::State& state) {
  Case c(1, false, 34);
  const bench::TbbExecutor tbb;
  bench::WithThreads(2, [&] {
    micro::PairedRatio(
        state, [&] { return c.Run(tbb); }, [&] { return c.Run(); });
  });
  state.counters["blocks"] = c.mdp.SweepBlocks();
}
BENCHMARK(BM_Ratio_FactoredTwoThreadsVsOneLearned)->Unit(benchmark::kMillisecond);

void BM_Ratio_FactoredTwoThreadsVsOneCamera16x8(benchmark::State& state) {
  Case c(1);
  const bench::TbbExecutor tbb;
  bench::WithThreads(2, [&] {
    micro::PairedRatio(
        state, [&] { return c.Run(tbb); }, [&] { return c.Run(); });
  });
  state.counters["blocks"] = c.mdp.SweepBlocks();
}
BENCHMARK(BM_Ratio_FactoredTwoThreadsVsOneCamera16x8)->Unit(benchmark::kMillisecond);

// The register-blocked dense kernel (solver/dense_kernel.h, candidate) against Eigen's product
// (baseline, what the sweep ran before issue 29), on the products of one two-factor sweep of the
// 16 x 8 camera: per action and per block of 7 ball rows, T = Pb[rows] W and U = T Po^T (130 x 130
// factors). Items: multiply-adds.
using RowMatrix = solver::DenseFactor;
struct Products {
  static constexpr int rows = 7;
  std::vector<RowMatrix> pb, pot;
  RowMatrix w, t, u;
  Products() : w(RowMatrix::Random(kCells, kCells)), t(rows, kCells), u(rows, kCells) {
    core::Rng rng(3);
    for (int a = 0; a < kActions; ++a) {
      pb.emplace_back(RandomStochastic(kCells, rng));
      pot.emplace_back(RowMatrix(RandomStochastic(kCells, rng)).transpose());
    }
  }
  long MultiplyAdds() const { return 2L * kActions * kCells * kCells * kCells; }
  long Ours() {
    for (int a = 0; a < kActions; ++a) {
      for (int b0 = 0; b0 < kCells; b0 += rows) {
        const int n = std::min(rows, kCells - b0);
        solver::DenseProduct(n, kCells, kCells, pb[a].data() + static_cast<long>(b0) * kCells, kCells, w.data(), kCells,
                             t.data(), kCells);
        solver::DenseProduct(n, kCells, kCells, t.data(), kCells, pot[a].data(), kCells, u.data(), kCells);
        benchmark::DoNotOptimize(u.data());
      }
    }
    return MultiplyAdds();
  }
  long Eigens() {
    for (int a = 0; a < kActions; ++a) {
      for (int b0 = 0; b0 < kCells; b0 += rows) {
        const int n = std::min(rows, kCells - b0);
        t.topRows(n).noalias() = pb[a].middleRows(b0, n) * w;
        u.topRows(n).noalias() = t.topRows(n) * pot[a];
        benchmark::DoNotOptimize(u.data());
      }
    }
    return MultiplyAdds();
  }
};

void BM_Ratio_DenseKernelVsEigenCamera16x8(benchmark::State& state) {
  Products p;
  micro::PairedRatio(
      state, [&] { return p.Ours(); }, [&] { return p.Eigens(); });
}
BENCHMARK(BM_Ratio_DenseKernelVsEigenCamera16x8)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return mmrl::micro::RunWithTargets(
      argc, argv,
      {{"BM_Ratio_HeadedVsTwoFactorPerState", "3-factor / 2-factor sweep, states per s", 0.80},
       {"BM_Ratio_HeldVsPerStepTwoFactor", "held / per-step sweep, 2 factors, states per s", 0.90},
       {"BM_Ratio_HeldVsPerStepHeaded", "held / per-step sweep, 3 factors, states per s", 0.90},
       {"BM_Ratio_FactoredTwoThreadsVsOneLearned", "factored 2 / 1 threads, 1,156 states", 1.6},
       {"BM_Ratio_FactoredTwoThreadsVsOneCamera16x8", "factored 2 / 1 threads, 16,900 states", 1.6},
       // AVX2 without FMA is twice SSE2's width: 2.0 is that width fully used over Eigen's packets.
       {"BM_Ratio_DenseKernelVsEigenCamera16x8", "dense kernel / Eigen, multiply-adds per s", 2.0}});
}
