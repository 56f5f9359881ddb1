// The opponent model's context factors: what, besides the opponent's own cell and the action, a
// behaviour's law P_b(o' | o, context, a) conditions on. Each factor is one function in its own
// file under bench/experiment/context/ (declared in context/factors.h) and one row of the table
// in context_factors.cpp; an ordered list of them (ContextList) is the context of
// `mmrl identifiability`'s laws (--context). The heading sector is the first; a factor may read
// the whole decision (its start and end observations, its action and length), so a transition
// such as the heading's change is a factor as a state is.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/agent.h"

namespace mmrl::bench {

/// What a factor's levels depend on: the design being measured.
struct ContextDesign {
  int heading_sectors = 1;  ///< the landmark's bearing sectors measured (1: no heading)
  int actions = 1;          ///< the robot's actions
  int cells = 1;            ///< cells per object (CellLayout::Count)
  int sectors = 1;          ///< bearing sectors of the cells (camera.sectors)
};

/// One decision of the exploring agent, as a factor sees it.
struct DecisionView {
  const core::Observation& from;  ///< at the decision's first control step
  const core::Observation& to;    ///< after its last
  int action = 0;
  int frames = 1;  ///< control steps it lasted
  /// The decision before it in the same episode: its action and the opponent's cell at its start
  /// (-1 at the episode's first decision).
  int previous_action = -1;
  int previous_cell = -1;
  /// Decisions in a row before this one with its action, in the same episode (0: the action just
  /// changed, or the episode's first decision): the age of the exploration's hold.
  int hold_age = 0;
};

/// One registered context factor.
struct ContextFactorRow {
  const char* name;  ///< what --context names it
  const char* doc;   ///< one line for the help and docs/identifiability.md
  /// True for a reference that reads the simulator's truth: it bounds what sensing could give, and
  /// no learner may use it (the ladder marks its rung; no learning design is built from it).
  bool reference = false;
  int (*levels)(const ContextDesign& design);                               ///< its values are 0 .. levels - 1
  int (*value)(const DecisionView& decision, const ContextDesign& design);  ///< in [0, levels)
};

/// The factor registered as `name`, or nullptr.
const ContextFactorRow* FindContextFactor(const std::string& name);
/// The registered factors' names, "heading, ...".
std::string KnownContextFactorNames();
/// (name, doc) of every registered factor, in table order.
std::vector<std::pair<std::string, std::string>> RegisteredContextFactors();

/// An ordered list of factors and the design they are read in: a decision's context index is
/// the mixed-radix number of the factors' values, the first factor the most significant, so the
/// list {heading} gives the heading sector itself and the empty list 0.
class ContextList {
 public:
  /// std::invalid_argument naming the factor for an unknown or repeated name.
  ContextList(const std::vector<std::string>& names, const ContextDesign& design);
  /// The heading alone when `design` has heading sectors, else nothing: the learner's context.
  static ContextList Default(const ContextDesign& design);

  /// The number of context values, the product of the factors' levels (1 for the empty list).
  int Levels() const { return levels_; }
  int Index(const DecisionView& decision) const;
  const std::vector<std::string>& Names() const { return names_; }

 private:
  ContextDesign design_;
  std::vector<std::string> names_;
  std::vector<const ContextFactorRow*> rows_;
  std::vector<int> radix_;
  int levels_ = 1;
};

}  // namespace mmrl::bench
