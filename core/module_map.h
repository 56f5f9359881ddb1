// Which learning module each opponent behaviour belongs to. The paper assigns modules by hand, one
// per behaviour ("stop", "left", "right"); experience is stored under the module of the behaviour
// in force, and the oracle acts with the module of the true behaviour. The map is data, so self
// module assignment (the paper's future work) can replace it without touching its users.
#pragma once

#include <string>
#include <vector>

namespace mmrl::core {

class ModuleMap {
 public:
  /// The paper's fixed assignment: module i learns behaviour i and is named after it.
  static ModuleMap OnePerBehaviour(const std::vector<std::string>& behaviours);

  /// `module_of_behaviour[b]` is the module of behaviour b, each in [0, module_names.size());
  /// every module must receive some behaviour. std::invalid_argument otherwise.
  ModuleMap(std::vector<std::string> module_names, std::vector<int> module_of_behaviour);
  /// Modules found in the data (self module assignment): `module_of_behaviour[b]` is the module
  /// most of behaviour b's experience went to, for reports and diagnostics only; a module may
  /// stand for no behaviour (split off one, or holding none's majority).
  static ModuleMap Learned(std::vector<std::string> module_names, std::vector<int> module_of_behaviour);

  int Modules() const { return static_cast<int>(names_.size()); }
  int Behaviours() const { return static_cast<int>(module_of_.size()); }
  /// Module of behaviour `b` in [0, Behaviours()).
  int ModuleOf(int b) const;
  /// Name of module `m`.
  const std::string& Name(int m) const { return names_.at(static_cast<std::size_t>(m)); }
  const std::vector<std::string>& Names() const { return names_; }
  /// The whole map, indexed by behaviour.
  const std::vector<int>& OfBehaviour() const { return module_of_; }

 private:
  ModuleMap(std::vector<std::string> module_names, std::vector<int> module_of_behaviour, bool every_module_used);
  std::vector<std::string> names_;
  std::vector<int> module_of_;
};

}  // namespace mmrl::core
