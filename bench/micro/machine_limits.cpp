// The machine's limits, measured in the same run as the planner benchmark so the planner's speed
// can be given as a ratio of them: a STREAM-style read of a large array (the bound of an explicit
// sweep, which streams its matrices) and the rate of y += p x on data in cache (the inner loop and
// bound of a factored sweep; the faster of the baseline and AVX2 builds, as the solver picks).
// Both on one thread and on two at once. Compiled with our flags (-ffp-contract=off, no
// -march=native), as the solver is, so the peak is the peak our code can reach. Prints JSON.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double Sum(const double* a, std::size_t n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (std::size_t i = 0; i + 4 <= n; i += 4) {
    s0 += a[i];
    s1 += a[i + 1];
    s2 += a[i + 2];
    s3 += a[i + 3];
  }
  return s0 + s1 + s2 + s3;
}

// GB/s of summing `n` doubles split over `threads` threads, best of `reps`.
double ReadBandwidth(std::size_t n, int threads, int reps) {
  std::vector<double> a(n, 1.0);
  double best = 1e300;
  std::vector<double> sums(static_cast<std::size_t>(threads));
  for (int r = 0; r < reps; ++r) {
    const auto t = Clock::now();
    std::vector<std::thread> pool;
    const std::size_t part = n / static_cast<std::size_t>(threads);
    for (int k = 0; k < threads; ++k) {
      pool.emplace_back(
          [&, k] { sums[static_cast<std::size_t>(k)] = Sum(a.data() + part * static_cast<std::size_t>(k), part); });
    }
    for (auto& th : pool) th.join();
    const double secs = std::chrono::duration<double>(Clock::now() - t).count();
    if (secs < best) best = secs;
  }
  if (sums[0] == 42) std::puts("");
  return static_cast<double>(n * sizeof(double)) / best / 1e9;
}

// GFLOP/s of y[i] += p * x[i] over arrays in cache (2 flops per element), best of `reps`: the
// inner loop of the factored sweep. Compiled for the baseline and, as the solver's kernel is, for
// AVX2 (without fused multiply-add).
inline __attribute__((always_inline)) double MultiplyAddRateImpl(std::size_t n, int passes, int reps) {
  std::vector<double> x(n, 1.0000001), y(n, 0.0);
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t = Clock::now();
    for (int p = 0; p < passes; ++p) {
      const double c = 1e-9 * (p + 1);
      double* __restrict yy = y.data();
      const double* __restrict xx = x.data();
      for (std::size_t i = 0; i < n; ++i) yy[i] += c * xx[i];
    }
    const double secs = std::chrono::duration<double>(Clock::now() - t).count();
    if (secs < best) best = secs;
  }
  if (y[n / 2] == 42) std::puts("");
  return 2.0 * static_cast<double>(n) * passes / best / 1e9;
}

__attribute__((noinline)) double MultiplyAddRate(std::size_t n, int passes, int reps) {
  return MultiplyAddRateImpl(n, passes, reps);
}

__attribute__((target("avx2"), noinline)) double MultiplyAddRateAvx2(std::size_t n, int passes, int reps) {
  return MultiplyAddRateImpl(n, passes, reps);
}

}  // namespace

int main() {
  const std::size_t n = std::size_t{1} << 26;  // 512 MiB, far beyond the caches
  const double bw1 = ReadBandwidth(n, 1, 5), bw2 = ReadBandwidth(n, 2, 5);
  const bool avx2 = __builtin_cpu_supports("avx2");
  auto rate = [&] {  // 64 KiB of data per thread: in L1/L2
    const double base = MultiplyAddRate(4096, 20000, 5);
    return avx2 ? std::max(base, MultiplyAddRateAvx2(4096, 20000, 5)) : base;
  };
  const double flops = rate();
  double pair[2] = {0, 0};  // both cores at once, each its own arrays
  {
    std::thread other([&] { pair[1] = rate(); });
    pair[0] = rate();
    other.join();
  }
  std::printf(
      "{\"read_gb_per_s\": {\"1\": %.3f, \"2\": %.3f}, \"multiply_add_gflop_per_s\": {\"1\": %.3f, \"2\": %.3f}}\n",
      bw1, bw2, flops, pair[0] + pair[1]);
  return 0;
}
