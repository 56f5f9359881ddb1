#include "core/module_map.h"

#include <stdexcept>

#include "common/check.h"

namespace mmrl::core {

ModuleMap ModuleMap::OnePerBehaviour(const std::vector<std::string>& behaviours) {
  std::vector<int> of(behaviours.size());
  for (std::size_t b = 0; b < of.size(); ++b) of[b] = static_cast<int>(b);
  return ModuleMap(behaviours, std::move(of));
}

ModuleMap::ModuleMap(std::vector<std::string> module_names, std::vector<int> module_of_behaviour)
    : ModuleMap(std::move(module_names), std::move(module_of_behaviour), true) {}

ModuleMap ModuleMap::Learned(std::vector<std::string> module_names, std::vector<int> module_of_behaviour) {
  return ModuleMap(std::move(module_names), std::move(module_of_behaviour), false);
}

ModuleMap::ModuleMap(std::vector<std::string> module_names, std::vector<int> module_of_behaviour,
                     bool every_module_used)
    : names_(std::move(module_names)), module_of_(std::move(module_of_behaviour)) {
  if (names_.empty()) throw std::invalid_argument("ModuleMap: at least one module is required");
  std::vector<bool> used(names_.size(), false);
  for (int m : module_of_) {
    if (m < 0 || m >= Modules()) {
      throw std::invalid_argument("ModuleMap: module index " + std::to_string(m) + " out of range [0, " +
                                  std::to_string(Modules()) + ")");
    }
    used[static_cast<std::size_t>(m)] = true;
  }
  for (std::size_t m = 0; m < used.size() && every_module_used; ++m) {
    if (!used[m]) throw std::invalid_argument("ModuleMap: module '" + names_[m] + "' has no behaviour");
  }
}

int ModuleMap::ModuleOf(int b) const {
  MMRL_ASSERT(b >= 0 && b < Behaviours());
  return module_of_[static_cast<std::size_t>(b)];
}

}  // namespace mmrl::core
