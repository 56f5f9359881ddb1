#include "bench/runner/progress.h"

#include <unistd.h>

namespace mmrl::bench {
namespace {

constexpr std::int64_t kRedrawNs = 100'000'000;  // at most 10 redraws a second

}  // namespace

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, long total, bool enabled, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && total > 0 && out != nullptr),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (!enabled_) return;
  std::lock_guard lock(draw_mutex_);
  Draw(done_.load(), true);
}

std::int64_t Progress::SinceStartNs() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Add(long n) {
  const long done = done_.fetch_add(n) + n;
  if (!enabled_) return;
  const std::int64_t now = SinceStartNs();
  if (now - last_draw_ns_.load(std::memory_order_relaxed) < kRedrawNs) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (now - last_draw_ns_.load(std::memory_order_relaxed) < kRedrawNs) return;  // another thread just drew
  last_draw_ns_.store(now, std::memory_order_relaxed);
  Draw(done, false);
}

void Progress::Draw(long done, bool final) {
  const double secs = static_cast<double>(SinceStartNs()) * 1e-9;
  std::fprintf(out_, "\r%-28s %8ld/%-8ld %3ld%%  %6.1f s%s", label_.c_str(), done, total_,
               total_ > 0 ? 100 * done / total_ : 100, secs, final ? "\n" : "");
  std::fflush(out_);
}

}  // namespace mmrl::bench
