// Checks of command-line values shared by several commands, with messages that say what was
// expected.
#pragma once

#include <CLI/CLI.hpp>

namespace mmrl::app {

/// --threads: a whole number from 0 (all cores) to bench::kMaxThreads. A count above the cores
/// is accepted and runs on the cores (the count printed is the count used).
CLI::Validator ThreadCount();

}  // namespace mmrl::app
