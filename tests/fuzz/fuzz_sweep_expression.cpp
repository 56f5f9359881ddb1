// Fuzz target: the sweep expression grammar. The input is one "keys=expression" argument (as on
// the command line). Beyond "no crash": a failure is std::invalid_argument (which the sweep
// loader turns into a located message), and an expression that parses re-prints as the explicit
// list of its values ("a,b,c", or "(a,b),(c,d)" when zipped), which parses to the same values.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/config/sweep_expression.h"

namespace {

std::string Print(const std::vector<std::vector<std::string>>& values, bool zipped) {
  std::string out;
  for (const auto& tuple : values) {
    std::string item;
    for (const auto& v : tuple) item += (item.empty() ? "" : ",") + v;
    out += (out.empty() ? "" : ",") + (zipped ? "(" + item + ")" : item);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t eq = input.find('=');
  if (eq == std::string::npos) return 0;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;
  try {
    keys = mmrl::bench::ParseSweepKeys(input.substr(0, eq));
    values = mmrl::bench::ParseSweepValues(keys, input.substr(eq + 1));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string printed = Print(values, keys.size() > 1);
  std::vector<std::vector<std::string>> again;
  try {
    again = mmrl::bench::ParseSweepValues(keys, printed);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "re-printed values do not parse: %s\n%s\n", e.what(), printed.c_str());
    std::abort();
  }
  if (again != values) {
    std::fprintf(stderr, "re-printed values parse to others: %s\n", printed.c_str());
    std::abort();
  }
  return 0;
}
