// Checks of command-line values shared by several commands, with messages that say what was
// expected.
#pragma once

#include <CLI/CLI.hpp>

namespace mmrl::app {

/// --threads: a whole number from 0 (all cores) to bench::kMaxThreads. A count above the cores
/// is accepted and runs on the cores (the count printed is the count used).
CLI::Validator ThreadCount();

/// A number > 0 (PositiveNumber), or >= 0 (NonNegativeNumber), finite. CLI11's own validators of
/// those names print their bound, the largest double, as 309 digits.
CLI::Validator PositiveNumber();
CLI::Validator NonNegativeNumber();

}  // namespace mmrl::app
