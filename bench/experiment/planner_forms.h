// The registered model forms and planning methods: one row each, read by the config check
// (planner.form, planner.method), the resource check, learning, and `mmrl plan`. A form is how a
// model is held for its sweeps; a method how it is solved.
#pragma once

#include <string>
#include <vector>

namespace mmrl::bench {

/// How a model is held.
enum class FormKind { kFactored, kExplicit, kExplicitCholmod };

struct ModelForm {
  const char* name;
  FormKind kind;
  const char* doc;
  bool learned;     ///< the learned modules can be planned in it (planner.form); else `mmrl plan` only
  bool joint;       ///< joint matrices: memory grows as K^4 H
  bool sweep_only;  ///< a sweep kernel: value iteration only
};

/// How a model is solved.
enum class MethodKind { kValueIteration, kPolicyIteration };

struct PlanMethod {
  const char* name;
  MethodKind kind;
  const char* doc;
  bool plans_holds;  ///< solves the semi-MDP of holds (decisions.at_state_changes)
};

/// Every form, in a fixed order.
const std::vector<ModelForm>& ModelForms();
/// Every method, in a fixed order.
const std::vector<PlanMethod>& PlanMethods();
/// The form or method named `name`, or nullptr.
const ModelForm* FindModelForm(const std::string& name);
const PlanMethod* FindPlanMethod(const std::string& name);
/// The form named `name`; std::invalid_argument when it is not registered (a checked config's is).
const ModelForm& ModelFormNamed(const std::string& name);
const PlanMethod& PlanMethodNamed(const std::string& name);

/// True for the forms the learned modules can be planned in (planner.form).
bool IsKnownModelForm(const std::string& name);
/// Their names, comma-separated.
std::string KnownModelForms();
/// True for the registered planning methods (planner.method).
bool IsKnownPlanMethod(const std::string& name);
/// Their names, comma-separated.
std::string KnownPlanMethods();

}  // namespace mmrl::bench
