// The schema of a declared record (common/record_fields.h) as JSON: its fields in order, each with
// its type, unit, meaning, store column and whether the CSVs carry it; nested records inline.
// What `mmrl schema` prints, so readers outside C++ (reports/mmrl_schema.py) take field names and
// units from the declarations rather than from lists of their own.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/record_fields.h"
#include "reports/record_json.h"

namespace mmrl::reports {

template <records::Record R>
std::string SchemaJson();

namespace detail {

// The JSON type of T ("integer", "real", "bool", "text", "list of ...", "record"), and for records
// (alone, optional or in lists) their fields.
template <class T>
std::pair<std::string, std::string> SchemaType() {
  if constexpr (records::Record<T>) {
    return {"record", SchemaJson<T>()};
  } else if constexpr (records::IsOptional<T>::value) {
    auto [type, fields] = SchemaType<typename T::value_type>();
    return {"optional " + type, fields};
  } else if constexpr (records::IsVector<T>::value) {
    auto [type, fields] = SchemaType<typename T::value_type>();
    return {"list of " + type, fields};
  } else if constexpr (std::is_same_v<T, bool>) {
    return {"bool", ""};
  } else if constexpr (std::is_integral_v<T>) {
    return {"integer", ""};
  } else if constexpr (std::is_floating_point_v<T>) {
    return {"real", ""};
  } else {
    static_assert(std::is_same_v<T, std::string>, "a record field is a number, a bool, text, a list or a record");
    return {"text", ""};
  }
}

}  // namespace detail

/// [{"name", "type", "unit", "doc", "column", "csv"[, "fields"]}, ...] of R.
template <records::Record R>
std::string SchemaJson() {
  std::string out = "[";
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<const R&>().*member)>;
    const auto [type, fields] = detail::SchemaType<T>();
    if (out.size() > 1) out += ", ";
    out += fmt::format(R"({{"name": {}, "type": {}, "unit": {}, "doc": {}, "column": {}, "csv": {})", JsonString(name),
                       JsonString(type), JsonString(col.unit), JsonString(col.doc),
                       JsonString(col.column ? col.column : name), col.in_csv ? "true" : "false");
    if (!fields.empty()) out += ", \"fields\": " + fields;
    out += "}";
  });
  return out + "]";
}

namespace detail {
template <class T>
struct Innermost {
  using type = T;
};
template <class T>
struct Innermost<std::optional<T>> : Innermost<T> {};
template <class T>
struct Innermost<std::vector<T>> : Innermost<T> {};
}  // namespace detail

/// Markdown table rows "| `field` | type | unit | meaning |" of R, nested records' fields after
/// their field as dotted names (`diagnostics.accuracy`).
template <records::Record R>
std::string SchemaMarkdownRows(const std::string& prefix = "") {
  std::string out;
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<const R&>().*member)>;
    const std::string type = detail::SchemaType<T>().first;
    out += fmt::format("| `{}{}` | {} | {} | {}{} |\n", prefix, name, type, col.unit, col.doc,
                       col.in_csv ? "" : " (not in the CSVs)");
    using Inner = typename detail::Innermost<T>::type;
    if constexpr (records::Record<Inner>) out += SchemaMarkdownRows<Inner>(prefix + name + ".");
  });
  return out;
}

}  // namespace mmrl::reports
