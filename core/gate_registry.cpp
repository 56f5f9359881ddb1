// The registered gates: adding a gating rule is one row here plus its class (its own file, with its
// line in core/CMakeLists.txt) and its test. The rows' descriptions are the help of `gate.kind`
// (`mmrl keys`) and are checked against docs/gates.md.
#include <fmt/format.h>

#include "common/registry.h"
#include "core/filter_gate.h"
#include "core/gate.h"
#include "core/hmm_gate.h"
#include "core/likelihood_gate.h"

namespace mmrl::core {
namespace {

struct GateRow {
  const char* name;
  const char* doc;  ///< one line: what the rule does and which gate.* settings it reads
  std::unique_ptr<Gate> (*make)(int modules, const GateConfig& config, const GateContext& context);
};

constexpr GateRow kGates[] = {
    {"softmax-product", "eq. 3, the paper's: product over the last T steps of a softmax, scaled by lambda, of p_i",
     [](int modules, const GateConfig& c, const GateContext&) -> std::unique_ptr<Gate> {
       return std::make_unique<SoftmaxProductGate>(modules, c);
     }},
    {"likelihood", "log g_i = sum of log p_i over the last T steps (MOSAIC-style, no lambda)",
     [](int modules, const GateConfig& c, const GateContext&) -> std::unique_ptr<Gate> {
       return std::make_unique<LikelihoodGate>(modules, c);
     }},
    {"filter",
     "exact Bayesian posterior over modules, reset to the prior at each behaviour redraw (knows the switch period; "
     "no window, no lambda)",
     [](int modules, const GateConfig& c, const GateContext& context) -> std::unique_ptr<Gate> {
       return std::make_unique<FilterGate>(modules, c, context);
     }},
    {"hmm",
     "HMM forward filter over modules with a switching hazard of 1/T per observed transition (not told the period; "
     "no lambda)",
     [](int modules, const GateConfig& c, const GateContext& context) -> std::unique_ptr<Gate> {
       return std::make_unique<HmmGate>(modules, c, context);
     }},
};

const GateRow* Find(const std::string& name) { return FindRow(kGates, name); }

}  // namespace

bool IsKnownGate(const std::string& name) { return Find(name) != nullptr; }

std::string KnownGateNames() { return RowNames(kGates); }

const char* GateKindDoc() {
  static const std::string doc = RowDocs(kGates, "gating rule.");
  return doc.c_str();
}

std::vector<std::pair<std::string, std::string>> RegisteredGates() { return RowPairs(kGates); }

std::unique_ptr<Gate> MakeGate(int modules, const GateConfig& config, const GateContext& context) {
  const GateRow* row = Find(config.kind);
  if (row == nullptr) {
    throw ParameterError("kind", fmt::format("unknown gate '{}', expected one of {}", config.kind, KnownGateNames()));
  }
  return row->make(modules, config, context);
}

}  // namespace mmrl::core
