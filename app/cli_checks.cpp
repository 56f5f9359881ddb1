#include "app/cli_checks.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "bench/runner/threads.h"

namespace mmrl::app {

namespace {

std::string Shown(const std::string& s) { return s.size() > 40 ? s.substr(0, 40) + "..." : s; }

CLI::Validator AtLeastZero(bool strict) {
  return CLI::Validator(
      [strict](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || v < 0 || (strict && v == 0)) {
          return fmt::format("expected a number {} 0, got '{}'", strict ? ">" : ">=", Shown(s));
        }
        return "";
      },
      strict ? "> 0" : ">= 0", strict ? "positive" : "non-negative");
}

}  // namespace

CLI::Validator PositiveNumber() { return AtLeastZero(true); }
CLI::Validator NonNegativeNumber() { return AtLeastZero(false); }

CLI::Validator ThreadCount() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        long v = -1;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || end != s.data() + s.size() || v < 0 || v > bench::kMaxThreads) {
          return fmt::format(
              "expected a whole number of worker threads from 0 (all cores) to {} (this machine has {} "
              "cores), got '{}'",
              bench::kMaxThreads, std::thread::hardware_concurrency(), Shown(s));
        }
        return "";
      },
      "0..1024", "thread count");
}

}  // namespace mmrl::app
