#include "core/log_window.h"

#include <algorithm>
#include <cmath>

namespace mmrl::core {

LogWindow::LogWindow(int modules, int window)
    : modules_(modules),
      window_(window),
      terms_(static_cast<std::size_t>(window) * static_cast<std::size_t>(modules), 0.0),
      prefix_(static_cast<std::size_t>(window + 1) * static_cast<std::size_t>(modules), 0.0),
      sums_(static_cast<std::size_t>(modules), 0.0) {}

void LogWindow::Reset() {
  std::fill(terms_.begin(), terms_.end(), 0.0);
  std::fill(prefix_.begin(), prefix_.end(), 0.0);
  std::fill(sums_.begin(), sums_.end(), 0.0);
  filled_ = head_ = 0;
}

void LogWindow::Commit() {
  const int written = head_;
  filled_ = std::min(filled_ + 1, window_);
  head_ = (head_ + 1) % window_;
  // Slots before `written` are unchanged since their partial sums were made; re-add from there.
  const std::size_t M = static_cast<std::size_t>(modules_);
  for (int k = written; k < filled_; ++k) {
    const double* before = &prefix_[static_cast<std::size_t>(k) * M];
    const double* term = &terms_[static_cast<std::size_t>(k) * M];
    double* after = &prefix_[static_cast<std::size_t>(k + 1) * M];
    for (std::size_t i = 0; i < M; ++i) after[i] = before[i] + term[i];
  }
  std::copy_n(&prefix_[static_cast<std::size_t>(filled_) * M], M, sums_.begin());
}

void SoftmaxOfLogsInto(std::span<const double> log_g, std::vector<double>& g) {
  g.resize(log_g.size());
  const double top = *std::max_element(log_g.begin(), log_g.end());
  if (top == -INFINITY) {
    std::fill(g.begin(), g.end(), 1.0 / static_cast<double>(g.size()));
    return;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) sum += g[i] = std::exp(log_g[i] - top);
  for (double& v : g) v /= sum;
}

int ArgMaxFirst(std::span<const double> v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i) {
    if (v[i] > v[best]) best = i;
  }
  return best;
}

}  // namespace mmrl::core
