#include "bench/runner/progress.h"

#include <unistd.h>

#include <cstdio>

namespace mmrl::bench {

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() {
  if (enabled_) Draw(done_.load(), true);
}

void Progress::Add(long n) {
  const long done = done_.fetch_add(n) + n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  last_draw_ = now;
  Draw(done, false);
}

void Progress::Draw(long done, bool final) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%-28s %8ld/%-8ld %3ld%%  %6.1f s%s", label_.c_str(), done, total_,
               total_ > 0 ? 100 * done / total_ : 100, secs, final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace mmrl::bench
