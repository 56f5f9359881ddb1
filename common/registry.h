// Lookups in a registry: a table of rows, each with a `name` (gates, opponent behaviours, agents,
// planner forms). One place for the two things every registry does: find a row by name, and list
// the names for messages and help ("a, b, c").
#pragma once

#include <iterator>
#include <string>
#include <string_view>

namespace mmrl {

/// The row of `rows` named `name`, or nullptr.
template <class Rows>
auto FindRow(const Rows& rows, std::string_view name) -> decltype(&*std::begin(rows)) {
  for (const auto& row : rows) {
    if (std::string_view(row.name) == name) return &row;
  }
  return nullptr;
}

/// The rows' names, comma-separated, in table order.
template <class Rows>
std::string RowNames(const Rows& rows) {
  std::string out;
  for (const auto& row : rows) {
    if (!out.empty()) out += ", ";
    out += row.name;
  }
  return out;
}

}  // namespace mmrl
