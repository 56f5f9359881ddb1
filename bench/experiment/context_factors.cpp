// The table of context factors (context_factor.h) and the context list's arithmetic.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "bench/experiment/context/factors.h"
#include "bench/experiment/context_factor.h"
#include "common/registry.h"

namespace mmrl::bench {
namespace {

constexpr int kMaxLevels = 1 << 20;  // context values at most: every law is dense over them

constexpr ContextFactorRow kFactors[] = {
    {.name = "heading",
     .doc = "the landmark's bearing sector at the decision's start, of the measured heading sectors (the "
            "heading in the state)",
     .levels = context::HeadingLevels,
     .value = context::HeadingValue},
    {.name = "heading-change",
     .doc = "the landmark's bearing sector at the decision's end: listed after heading, the heading's change "
            "h -> h' (the robot's own turning)",
     .levels = context::HeadingLevels,  // the same sectors, at the decision's end
     .value = context::HeadingChangeValue},
    {.name = "previous-action",
     .doc = "the previous decision's action in the episode (none at its first): the robot's motion lags its "
            "commands",
     .levels = context::PreviousActionLevels,
     .value = context::PreviousActionValue},
    {.name = "previous-cell",
     .doc = "the opponent's cell at the previous decision's start (none at the first): with its cell now, a "
            "second-order law",
     .levels = context::PreviousCellLevels,
     .value = context::PreviousCellValue},
    {.name = "hold-age",
     .doc = "the age of the exploration's hold: decisions in a row before this one with its action (0: it just "
            "changed; 7: 7 or more): the robot's speed lags a new command",
     .levels = context::HoldAgeLevels,
     .value = context::HoldAgeValue},
    {.name = "ball-move",
     .doc = "the ball's move across the decision: the signs of its sector's and ring's change, or not seen at "
            "either end (the robot's own motion, read from the other object)",
     .levels = context::BallMoveLevels,
     .value = context::BallMoveValue},
    {.name = "opponent-motion",
     .doc = "reference, the simulator's truth (no learner may use it): the sign of the opponent's world-x "
            "displacement on the decision's first step",
     .reference = true,
     .levels = context::OpponentMotionLevels,
     .value = context::OpponentMotionValue},
};

}  // namespace

const ContextFactorRow* FindContextFactor(const std::string& name) { return FindRow(kFactors, name); }

std::string KnownContextFactorNames() { return RowNames(kFactors); }

std::vector<std::pair<std::string, std::string>> RegisteredContextFactors() { return RowPairs(kFactors); }

ContextList::ContextList(const std::vector<std::string>& names, const ContextDesign& design)
    : design_(design), names_(names) {
  for (const auto& name : names) {
    const ContextFactorRow* row = FindContextFactor(name);
    if (row == nullptr) {
      throw std::invalid_argument("unknown context factor '" + name + "', expected one of " +
                                  KnownContextFactorNames());
    }
    if (std::find(rows_.begin(), rows_.end(), row) != rows_.end()) {
      throw std::invalid_argument("context factor '" + name + "' is listed twice");
    }
    rows_.push_back(row);
    radix_.push_back(std::max(1, row->levels(design_)));
    if (levels_ > kMaxLevels / radix_.back()) {
      throw std::invalid_argument("the " + std::to_string(names.size()) + " context factors have more than " +
                                  std::to_string(kMaxLevels) + " values together");
    }
    levels_ *= radix_.back();
  }
}

ContextList ContextList::Default(const ContextDesign& design) {
  return design.heading_sectors > 1 ? ContextList({"heading"}, design) : ContextList({}, design);
}

int ContextList::Index(const DecisionView& decision) const {
  int x = 0;
  for (std::size_t f = 0; f < rows_.size(); ++f) x = x * radix_[f] + rows_[f]->value(decision, design_);
  return x;
}

}  // namespace mmrl::bench
