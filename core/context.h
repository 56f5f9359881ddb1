// The opponent model's context: what, besides the opponent's own cell and the action, a module's
// law P(o' | o, c, a) conditions on. The context is an ordered list of state factors; each factor
// is one function set (a StateFactorRow) in its own file under core/context/ and one row of the
// table in core/context.cpp. The heading sector (camera.heading_sectors > 1) is the first; the
// paper's state has none. The context's value c is the mixed-radix number of the factors' levels,
// the first factor the most significant, so the list {heading} gives the heading sector itself and
// the empty list 0 (CellLayout::ContextValue).
//
// Each factor moves by its own law, estimated from counts n(f, a, f') that every module shares (the
// heading's, like the ball's, does not depend on the opponent's behaviour), so the context's law is
// the product of the factors' laws, P(c' | c, a) = prod_f P_f(c'_f | c_f, a), and the planner's
// context factor (solver/factored_mdp.h, Pc) is their Kronecker product: the MDP is still planned
// without its joint matrix. A factor whose value is a transition rather than a state (the heading's
// change, the ball's move) does not fit this form; the next issues extend it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mmrl::core {

struct Observation;

/// One registered state factor of the opponent model's context.
struct StateFactorRow {
  const char* name;  ///< its name in messages and docs
  const char* doc;   ///< one line for the docs
  /// Its level at an observation, in [0, levels) (the world computes what it reads).
  int (*value)(const Observation& o, int levels);
  /// The level of the mirror image (the reflection across the robot's heading, the mirror gate's
  /// symmetry): an involution on [0, levels).
  int (*mirror)(int level, int levels);
};

/// One factor of a layout's context: a registered row and its number of levels (>= 2).
struct StateFactor {
  const StateFactorRow* row = nullptr;
  int levels = 1;
};

/// The factor registered as `name`, or nullptr.
const StateFactorRow* FindStateFactor(const std::string& name);
/// The registered factors' names, "heading, ...".
std::string KnownStateFactorNames();
/// (name, doc) of every registered factor, in table order.
std::vector<std::pair<std::string, std::string>> RegisteredStateFactors();

/// The context of a camera with `sectors` heading sectors: the heading factor alone when
/// sectors > 1, else none (the paper's state).
std::vector<StateFactor> HeadingContext(int sectors);

}  // namespace mmrl::core
