#include "core/log_window.h"

#include <algorithm>
#include <cmath>

namespace mmrl::core {

LogWindow::LogWindow(int modules, int window)
    : modules_(modules),
      window_(window),
      terms_(static_cast<std::size_t>(window) * static_cast<std::size_t>(modules), 0.0),
      prefix_(static_cast<std::size_t>(window + 1) * static_cast<std::size_t>(modules), 0.0) {}

void LogWindow::Reset() {
  std::fill(terms_.begin(), terms_.end(), 0.0);
  std::fill(prefix_.begin(), prefix_.end(), 0.0);
  filled_ = head_ = 0;
}

namespace {

// prefix row k + 1 = prefix row k + terms row k, for k in [from, to): the running sums stay in
// registers (M fixed at compile time) instead of going through memory from one row to the next.
template <int M>
void AddRows(const double* terms, double* prefix, int from, int to) {
  double acc[M];
  for (int i = 0; i < M; ++i) acc[i] = prefix[from * M + i];
  for (int k = from; k < to; ++k) {
    for (int i = 0; i < M; ++i) prefix[(k + 1) * M + i] = acc[i] = acc[i] + terms[k * M + i];
  }
}

void AddRows(const double* terms, double* prefix, int from, int to, int M) {
  for (int k = from; k < to; ++k) {
    for (int i = 0; i < M; ++i) prefix[(k + 1) * M + i] = prefix[k * M + i] + terms[k * M + i];
  }
}

}  // namespace

void LogWindow::Commit() {
  const int written = head_;
  filled_ = std::min(filled_ + 1, window_);
  head_ = (head_ + 1) % window_;
  // Slots before `written` are unchanged since their partial sums were made; re-add from there.
  const double* terms = terms_.data();
  double* prefix = prefix_.data();
  switch (modules_) {
    case 1:
      AddRows<1>(terms, prefix, written, filled_);
      break;
    case 2:
      AddRows<2>(terms, prefix, written, filled_);
      break;
    case 3:
      AddRows<3>(terms, prefix, written, filled_);
      break;
    case 4:
      AddRows<4>(terms, prefix, written, filled_);
      break;
    default:
      AddRows(terms, prefix, written, filled_, modules_);
  }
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
