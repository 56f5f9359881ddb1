#include "bench/experiment_config.h"

#include <stdexcept>

#include <fmt/format.h>

namespace mmrl::bench {

void ExperimentConfig::Validate() const {
  spec.Validate();
  if (eval.trials < 1) throw std::invalid_argument(fmt::format("eval.trials: expected an integer >= 1, got {}", eval.trials));
}

}  // namespace mmrl::bench
