#include "app/cli_checks.h"

#include <charconv>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "bench/runner/threads.h"

namespace mmrl::app {

CLI::Validator ThreadCount() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        long v = -1;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || end != s.data() + s.size() || v < 0 || v > bench::kMaxThreads) {
          return fmt::format("expected a whole number of worker threads from 0 (all cores) to {} (this machine has {} "
                             "cores), got '{}'",
                             bench::kMaxThreads, std::thread::hardware_concurrency(), s.size() > 40 ? s.substr(0, 40) + "..." : s);
        }
        return "";
      },
      "0..1024", "thread count");
}

}  // namespace mmrl::app
