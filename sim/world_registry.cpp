// The table of worlds: one row per world (sim/world.h).
#include "common/registry.h"
#include "sim/field_world.h"
#include "sim/synthetic_world.h"
#include "sim/trial.h"
#include "sim/world.h"

namespace mmrl::sim {
namespace {

constexpr WorldRow kWorlds[] = {
    {.name = "field",
     .doc = "the paper's Box2D field: robot, ball and opponent seen through the omni-directional camera",
     .run = RunFieldTrial,
     .validate = nullptr},
    {.name = "synthetic",
     .doc = "a discrete stand-in without Box2D (section synthetic): the positive control of explore, fit, plan, "
            "gate and diagnostics, with a per-step KL between behaviours known in closed form",
     .run = RunSyntheticTrial,
     .validate = ValidateSynthetic},
};

}  // namespace

const WorldRow* FindWorld(const std::string& name) { return FindRow(kWorlds, name); }

bool IsKnownWorld(const std::string& name) { return FindWorld(name) != nullptr; }

std::string KnownWorldNames() { return RowNames(kWorlds); }

const char* WorldDoc() {
  static const std::string doc = RowDocs(kWorlds, "the world a trial runs in.");
  return doc.c_str();
}

std::vector<std::pair<std::string, std::string>> RegisteredWorlds() { return RowPairs(kWorlds); }

}  // namespace mmrl::sim
