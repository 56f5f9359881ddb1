#include "core/log_window.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace mmrl::core {
namespace {

// The window's sums are the fresh sums over its slots in slot order, bit for bit, however the
// partial sums are reused: while it fills, after it wraps, and with -inf terms entering and
// leaving (p = 0 observations). The reference adds every slot from 0 after every step.
TEST(LogWindow, SumsAreTheFreshSlotOrderSumsBitForBit) {
  for (const int T : {1, 2, 7, 30}) {
    for (const int M : {1, 2, 3, 4, 5}) {  // the kernels for 1 to 4 modules and the general one
      LogWindow w(M, T);
      std::vector<double> slots(static_cast<std::size_t>(T * M), 0.0);
      int filled = 0, head = 0;
      std::mt19937_64 rng(static_cast<std::uint64_t>(T * 10 + M));
      std::uniform_real_distribution<double> u(-40.0, 0.0);
      for (int step = 0; step < 5 * T + 3; ++step) {
        if (step == 2 * T + 1) {  // an episode boundary in the middle
          w.Reset();
          std::fill(slots.begin(), slots.end(), 0.0);
          filled = head = 0;
        }
        const std::span<double> next = w.Next();
        for (int i = 0; i < M; ++i) {
          const double v = (step + i) % 11 == 0 ? -INFINITY : u(rng);
          next[static_cast<std::size_t>(i)] = v;
          slots[static_cast<std::size_t>(head * M + i)] = v;
        }
        w.Commit();
        filled = std::min(filled + 1, T);
        head = (head + 1) % T;
        for (int i = 0; i < M; ++i) {
          double want = 0.0;
          for (int k = 0; k < filled; ++k) want += slots[static_cast<std::size_t>(k * M + i)];
          ASSERT_EQ(std::bit_cast<std::uint64_t>(want),
                    std::bit_cast<std::uint64_t>(w.Sums()[static_cast<std::size_t>(i)]))
              << "T " << T << " M " << M << " step " << step << " module " << i;
        }
      }
    }
  }
}

}  // namespace
}  // namespace mmrl::core
