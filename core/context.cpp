// The table of the opponent model's state factors (context.h), and the layout's context
// arithmetic (cells.h).
#include "core/context.h"

#include <stdexcept>
#include <string>

#include "common/registry.h"
#include "core/agent.h"
#include "core/cells.h"
#include "core/context/factors.h"

namespace mmrl::core {
namespace {

constexpr StateFactorRow kFactors[] = {
    {.name = "heading",
     .doc = "the far goal's bearing sector in the image, of camera.heading_sectors sectors (the robot's heading "
            "on the field)",
     .value = context::HeadingValue,
     .mirror = context::HeadingMirror},
};

}  // namespace

const StateFactorRow* FindStateFactor(const std::string& name) { return FindRow(kFactors, name); }
std::string KnownStateFactorNames() { return RowNames(kFactors); }
std::vector<std::pair<std::string, std::string>> RegisteredStateFactors() { return RowPairs(kFactors); }

std::vector<StateFactor> HeadingContext(int sectors) {
  if (sectors <= 1) return {};
  return {{FindStateFactor("heading"), sectors}};
}

int CellLayout::ContextValue(const Observation& o) const {
  int c = 0;
  for (const StateFactor& f : context_) c = c * f.levels + f.row->value(o, f.levels);
  return c;
}

int CellLayout::FactorLevel(int c, int f) const {
  for (int g = static_cast<int>(context_.size()) - 1; g > f; --g) c /= context_[static_cast<std::size_t>(g)].levels;
  return c % context_[static_cast<std::size_t>(f)].levels;
}

int CellLayout::MirrorContext(int c) const {
  int out = 0;
  for (int f = 0; f < static_cast<int>(context_.size()); ++f) {
    const StateFactor& factor = context_[static_cast<std::size_t>(f)];
    out = out * factor.levels + factor.row->mirror(FactorLevel(c, f), factor.levels);
  }
  return out;
}

void CellLayout::Validate() const {
  if (sectors < 1 || rings < 1) {
    throw std::invalid_argument("CellLayout: sectors and rings must be >= 1, got " + std::to_string(sectors) + " x " +
                                std::to_string(rings));
  }
  for (const StateFactor& f : context_) {
    if (f.row == nullptr || f.levels < 2) {
      throw std::invalid_argument("CellLayout: a context factor needs a registered row and >= 2 levels, got " +
                                  std::string(f.row ? f.row->name : "none") + " with " + std::to_string(f.levels));
    }
  }
}

}  // namespace mmrl::core
