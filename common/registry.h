// Lookups in a registry: a table of rows, each with a `name` (gates, opponent behaviours, agents,
// planner forms). One place for what every registry does: find a row by name, list the names for
// messages ("a, b, c"), and the rows' docs for help and documentation.
#pragma once

#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

/// `intro` and then " name: doc;" for every row, the last ';' dropped: the help of a key whose
/// values are the rows.
template <class Rows>
std::string RowDocs(const Rows& rows, std::string intro) {
  for (const auto& row : rows) intro += std::string(" ") + row.name + ": " + row.doc + ";";
  if (!intro.empty() && intro.back() == ';') intro.pop_back();
  return intro;
}

/// (name, doc) of every row, in table order.
template <class Rows>
std::vector<std::pair<std::string, std::string>> RowPairs(const Rows& rows) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& row : rows) out.emplace_back(row.name, row.doc);
  return out;
}

}  // namespace mmrl
