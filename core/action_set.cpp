#include "core/action_set.h"

#include <limits>
#include <stdexcept>

namespace mmrl::core {

ActionSet::ActionSet(std::vector<double> levels) {
  if (levels.empty()) throw std::invalid_argument("ActionSet: levels must not be empty");
  for (double l : levels) {
    if (!(l >= -1.0 && l <= 1.0)) throw std::invalid_argument("ActionSet: each level must be in [-1, 1]");
  }
  for (double left : levels) {
    for (double right : levels) commands_.push_back({left, right});
  }
  const int n = static_cast<int>(levels.size());  // action li * n + ri is (levels[li], levels[ri])
  for (int li = 0; li < n; ++li) {
    for (int ri = 0; ri < n; ++ri) mirror_.push_back(ri * n + li);
  }
}

int ActionSet::Nearest(double left, double right) const {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < Size(); ++a) {
    const double dl = commands_[a].left - left;
    const double dr = commands_[a].right - right;
    const double d = dl * dl + dr * dr;
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  return best;
}

}  // namespace mmrl::core
