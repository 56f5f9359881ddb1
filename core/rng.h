// Deterministic random numbers owned by one trial: SplitMix64 seeding, xoshiro256** stream,
// doubles mapped from raw bits (never std::*_distribution, whose output is implementation-defined).
#pragma once

#include <cstdint>

namespace mmrl::core {

/// One SplitMix64 step: a bijective 64-bit mixer used to derive and combine seeds.
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of one trial from (base seed, sweep point, learning seed, trial index); never from
/// threads, clocks or scheduling order.
constexpr std::uint64_t TrialSeed(std::uint64_t base, std::uint64_t point, std::uint64_t learn_seed,
                                  std::uint64_t trial_index) {
  std::uint64_t h = SplitMix64(base);
  h = SplitMix64(h ^ point);
  h = SplitMix64(h ^ learn_seed);
  return SplitMix64(h ^ trial_index);
}

/// xoshiro256** generator; a trial owns one and passes it by reference.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& w : s_) {
      x = SplitMix64(x);
      w = x;
    }
  }

  /// Next raw 64 bits.
  std::uint64_t Next() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) from the top 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  /// Uniform integer in [0, n), n > 0 (multiply-shift; bias below 2^-32 for n < 2^32).
  int Index(int n) { return static_cast<int>(((Next() >> 32) * static_cast<std::uint64_t>(n)) >> 32); }

 private:
  static constexpr std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace mmrl::core
