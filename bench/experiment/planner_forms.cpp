#include "bench/experiment/planner_forms.h"

#include <stdexcept>

#include "common/registry.h"

namespace mmrl::bench {

const std::vector<ModelForm>& ModelForms() {
  static const std::vector<ModelForm> table = {
      {"factored", FormKind::kFactored, "Kronecker factors (eq. 1), never the joint matrix", true, false, false},
      {"explicit", FormKind::kExplicit, "every joint matrix in compressed rows, our CSR sweep (the reference form)",
       true, true, false},
      {"explicit-cholmod", FormKind::kExplicitCholmod, "joint matrices swept by cholmod_sdmult (`mmrl plan` only)",
       false, true, true},
  };
  return table;
}

const std::vector<PlanMethod>& PlanMethods() {
  static const std::vector<PlanMethod> table = {
      {"value-iteration", MethodKind::kValueIteration, "Jacobi sweeps until the Bellman residual < tolerance", true},
      {"policy-iteration", MethodKind::kPolicyIteration,
       "exact evaluation by a sparse LU (UMFPACK) until the policy is stable", false},
  };
  return table;
}

const ModelForm* FindModelForm(const std::string& name) { return FindRow(ModelForms(), name); }
const PlanMethod* FindPlanMethod(const std::string& name) { return FindRow(PlanMethods(), name); }

const ModelForm& ModelFormNamed(const std::string& name) {
  if (const ModelForm* f = FindModelForm(name)) return *f;
  throw std::invalid_argument("unknown model form '" + name + "', expected one of " + RowNames(ModelForms()));
}

const PlanMethod& PlanMethodNamed(const std::string& name) {
  if (const PlanMethod* m = FindPlanMethod(name)) return *m;
  throw std::invalid_argument("unknown planning method '" + name + "', expected one of " + RowNames(PlanMethods()));
}

bool IsKnownModelForm(const std::string& name) {
  const ModelForm* f = FindModelForm(name);
  return f != nullptr && f->learned;
}

std::string KnownModelForms() {
  std::string out;
  for (const auto& f : ModelForms()) {
    if (f.learned) out += (out.empty() ? "" : ", ") + std::string(f.name);
  }
  return out;
}

bool IsKnownPlanMethod(const std::string& name) { return FindPlanMethod(name) != nullptr; }

std::string KnownPlanMethods() { return RowNames(PlanMethods()); }

}  // namespace mmrl::bench
