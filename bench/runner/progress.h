// A progress line on stderr for long work ("trials chaser  1234/2000  61%  3.2 s"), shown only
// when stderr is a terminal and redrawn at most 10 times a second. Thread-safe; display only.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace mmrl::bench {

class Progress {
 public:
  /// `total` units of work labelled `label`; `enabled` = false silences it.
  Progress(std::string label, long total, bool enabled);
  ~Progress();
  /// Records `n` finished units (any thread).
  void Add(long n = 1);

 private:
  void Draw(long done, bool final);
  std::string label_;
  long total_;
  bool enabled_;
  std::atomic<long> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// True when stderr is a terminal.
bool StderrIsTerminal();

}  // namespace mmrl::bench
