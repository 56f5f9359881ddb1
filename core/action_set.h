// The robot's action set (Fig. 4b of the paper): each action is a pair of wheel commands, as
// fractions of the maximum wheel force, drawn from a grid of levels per wheel.
#pragma once

#include <vector>

namespace mmrl::core {

/// One action: left and right wheel commands in [-1, 1] (fraction of the maximum force).
struct WheelCommand {
  double left = 0.0;
  double right = 0.0;
};

/// The discrete action set: every (left, right) pair of `levels` (default {-1, 0, 1}: 9 actions).
class ActionSet {
 public:
  /// Builds the grid; levels must be non-empty and each in [-1, 1] (std::invalid_argument).
  explicit ActionSet(std::vector<double> levels = {-1.0, 0.0, 1.0});

  /// Number of actions.
  int Size() const { return static_cast<int>(commands_.size()); }
  /// Wheel command of action a in [0, Size()).
  const WheelCommand& Command(int a) const { return commands_[a]; }
  /// The action whose command is nearest to (left, right).
  int Nearest(double left, double right) const;
  /// The mirror image of action a (wheels swapped: (left, right) -> (right, left)); the grid
  /// always holds it. Mirror(Mirror(a)) == a.
  int Mirror(int a) const { return mirror_[a]; }

 private:
  std::vector<WheelCommand> commands_;
  std::vector<int> mirror_;
};

}  // namespace mmrl::core
