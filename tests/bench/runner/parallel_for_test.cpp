#include "bench/runner/parallel_for.h"
#include "bench/runner/threads.h"

#include <gtest/gtest.h>

#include <atomic>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace mmrl::bench {
namespace {

// Throws for indices 3, 7, 11, ... (with `.at()` past the end for 7, as an agent bug would).
void ThrowSome(int i, std::vector<int>& ran) {
  ran[static_cast<std::size_t>(i)] = 1;
  if (i % 4 != 3) return;
  if (i == 7) (void)std::vector<int>{}.at(1);
  throw std::runtime_error("boom " + std::to_string(i));
}

// Runs ParallelFor over ThrowSome and returns the single error's message ("" if none).
std::string ErrorAt(int n, int threads, std::vector<int>& ran) {
  try {
    ParallelFor(n, threads, [&](int i) { ThrowSome(i, ran); });
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ParallelFor, RunsEveryIndexOnceAtAnyThreadCount) {
  for (int threads : {0, 1, 2, 3}) {
    std::vector<std::atomic<int>> hits(1000);
    ParallelFor(1000, threads, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); });
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << "threads " << threads << " i " << i;
  }
}

// The count reported is the count used: never more than the cores TBB runs (asking for 100000
// once crashed TBB's allocator), and at least one.
TEST(ParallelFor, ThreadCountsBeyondTheCoresRunOnTheCoresAndSaySo) {
  const int cores = EffectiveThreads(0);
  EXPECT_GE(cores, 1);
  EXPECT_EQ(EffectiveThreads(1), 1);
  EXPECT_EQ(EffectiveThreads(100000), cores);
  EXPECT_EQ(EffectiveThreads(kMaxThreads), cores);
  std::vector<std::atomic<int>> hits(64);
  ParallelFor(64, 100000, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); });
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(ParallelFor, OneClearErrorForTheLowestFailingIndexAtOneAndTwoThreads) {
  std::vector<int> ran1(40, 0), ran2(40, 0);
  const std::string one = ErrorAt(40, 1, ran1);
  const std::string two = ErrorAt(40, 2, ran2);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, "index 3 failed: boom 3 (10 of 40 failed; the lowest is shown)");
  EXPECT_EQ(ran1, std::vector<int>(40, 1)) << "indices after a failure must still run";
  EXPECT_EQ(ran2, std::vector<int>(40, 1)) << "indices after a failure must still run";
}

TEST(ParallelFor, NonThrowingIndicesStillFillTheirSlots) {
  for (int threads : {1, 2}) {
    std::vector<int> slots(64, -1);
    EXPECT_THROW(ParallelFor(64, threads,
                             [&](int i) {
                               if (i == 0 || i == 63) throw std::out_of_range("edge");
                               slots[static_cast<std::size_t>(i)] = i * i;
                             }),
                 std::runtime_error);
    for (int i = 1; i < 63; ++i) EXPECT_EQ(slots[static_cast<std::size_t>(i)], i * i) << "threads " << threads;
  }
}

TEST(ParallelFor, ErrorNamesTheIndexWithTheDescriberAndNestsTheOriginal) {
  try {
    ParallelFor(
        5, 2,
        [](int i) {
          if (i >= 2) (void)std::vector<int>{}.at(static_cast<std::size_t>(i));
        },
        [](int i) { return "trial " + std::to_string(i) + " (seed 99)"; });
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("trial 2 (seed 99) failed: ", 0), 0u) << what;
    EXPECT_NE(what.find("(3 of 5 failed"), std::string::npos) << what;
    EXPECT_THROW(std::rethrow_if_nested(e), std::out_of_range);
  }
}

TEST(ParallelFor, NonStandardExceptionsAreReportedToo) {
  try {
    ParallelFor(3, 2, [](int i) {
      if (i == 1) throw 42;
    });
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("index 1 failed: unknown exception"), std::string::npos) << e.what();
  }
}

TEST(ParallelFor, RejectsNegativeArguments) {
  EXPECT_THROW(ParallelFor(-1, 1, [](int) {}), std::invalid_argument);
  EXPECT_THROW(ParallelFor(1, -1, [](int) {}), std::invalid_argument);
  EXPECT_NO_THROW(ParallelFor(0, 2, [](int) { throw std::logic_error("never called"); }));
}

TEST(ParallelFor, StdThreadExecutorRunsEveryIndexOnce) {
  for (int workers : {1, 2, 5, 100}) {
    std::vector<std::atomic<int>> hits(257);
    detail::RunOnStdThreads(257, workers, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); });
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << "workers " << workers << " i " << i;
  }
  detail::RunOnStdThreads(0, 2, [](int) { ADD_FAILURE() << "no index to run"; });
}

}  // namespace
}  // namespace mmrl::bench
