// A progress line for long work ("trials chaser  1234/2000  61%  3.2 s"), written to stderr (or
// `out`) only when enabled and redrawn at most 10 times a second. Thread-safe; display only.
// Add() is lock-free until a redraw is due: the last-draw time is an atomic (nanoseconds since
// start), and the draw itself happens under a mutex that a busy thread skips rather than waits on.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace mmrl::bench {

/// A thread-safe progress line for `total` units of work.
class Progress {
 public:
  /// `total` units of work labelled `label`; `enabled` = false silences it; the line goes to `out`.
  Progress(std::string label, long total, bool enabled, std::FILE* out = stderr);
  /// Draws the final line (with a newline) when enabled.
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Records `n` finished units (any thread).
  void Add(long n = 1);
  /// Units recorded so far.
  long Done() const { return done_.load(); }

 private:
  std::int64_t SinceStartNs() const;
  void Draw(long done, bool final);
  std::string label_;
  long total_;
  bool enabled_;
  std::FILE* out_;
  std::atomic<long> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<std::int64_t> last_draw_ns_{0};  ///< time of the last draw, ns since start_
};

/// True when stderr is a terminal.
bool StderrIsTerminal();

}  // namespace mmrl::bench
