// The registered gates: adding a gating rule is one row here plus its class.
#include <fmt/format.h>

#include "core/filter_gate.h"
#include "core/gate.h"
#include "core/hmm_gate.h"
#include "core/likelihood_gate.h"

namespace mmrl::core {
namespace {

struct GateRow {
  const char* name;
  std::unique_ptr<Gate> (*make)(int modules, const GateConfig& config, const GateContext& context);
};

constexpr GateRow kGates[] = {
    {"softmax-product",  // eq. 3, the paper's
     [](int modules, const GateConfig& c, const GateContext&) -> std::unique_ptr<Gate> {
       return std::make_unique<SoftmaxProductGate>(modules, c);
     }},
    {"likelihood",
     [](int modules, const GateConfig& c, const GateContext&) -> std::unique_ptr<Gate> {
       return std::make_unique<LikelihoodGate>(modules, c);
     }},
    {"filter",
     [](int modules, const GateConfig& c, const GateContext& context) -> std::unique_ptr<Gate> {
       return std::make_unique<FilterGate>(modules, c, context);
     }},
    {"hmm",  // switching-aware, not told the period (issue 18)
     [](int modules, const GateConfig& c, const GateContext& context) -> std::unique_ptr<Gate> {
       return std::make_unique<HmmGate>(modules, c, context);
     }},
};

const GateRow* Find(const std::string& name) {
  for (const auto& row : kGates) {
    if (name == row.name) return &row;
  }
  return nullptr;
}

}  // namespace

bool IsKnownGate(const std::string& name) { return Find(name) != nullptr; }

std::string KnownGateNames() {
  std::string out;
  for (const auto& row : kGates) out += (out.empty() ? "" : ", ") + std::string(row.name);
  return out;
}

std::unique_ptr<Gate> MakeGate(int modules, const GateConfig& config, const GateContext& context) {
  const GateRow* row = Find(config.kind);
  if (row == nullptr) {
    throw ParameterError("kind", fmt::format("unknown gate '{}', expected one of {}", config.kind, KnownGateNames()));
  }
  return row->make(modules, config, context);
}

}  // namespace mmrl::core
