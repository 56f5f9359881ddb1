#include "bench/runner/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace mmrl::bench {
namespace {

// Everything written to `f` so far.
std::string Contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text.push_back(static_cast<char>(c));
  return text;
}

// Several threads Add() to an enabled Progress for well over one redraw interval (100 ms), so
// redraws and their time checks overlap. Under ThreadSanitizer this caught the last-draw time
// being read outside the lock that guards its write.
TEST(Progress, AddFromManyThreadsCountsEverythingAndRedraws) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  constexpr int kThreads = 4, kEach = 1500;
  {
    Progress progress("race check", kThreads * kEach, true, out);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&] {
        for (int k = 0; k < kEach; ++k) {
          progress.Add();
          if (k % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(1000));
        }
      });
    for (auto& th : threads) th.join();
    EXPECT_EQ(progress.Done(), kThreads * kEach);
  }
  const std::string text = Contents(out);
  std::fclose(out);
  EXPECT_GE(std::count(text.begin(), text.end(), '\r'), 2) << "expected an intermediate redraw:\n" << text;
  EXPECT_NE(text.find("6000/6000"), std::string::npos) << text;
  EXPECT_NE(text.find("100%"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(Progress, DisabledWritesNothingButStillCounts) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    Progress progress("quiet", 10, false, out);
    progress.Add(4);
    progress.Add();
    EXPECT_EQ(progress.Done(), 5);
  }
  EXPECT_EQ(Contents(out), "");
  std::fclose(out);
}

}  // namespace
}  // namespace mmrl::bench
