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

namespace detail {

// The JSON type of T: "integer", "real", "bool", "text", "record", "optional record", "list of ...".
template <class T>
std::string SchemaType() {
  if constexpr (records::Record<T>) {
    return "record";
  } else if constexpr (records::IsOptional<T>::value) {
    return "optional " + SchemaType<typename T::value_type>();
  } else if constexpr (records::IsVector<T>::value) {
    return "list of " + SchemaType<typename T::value_type>();
  } else if constexpr (std::is_same_v<T, bool>) {
    return "bool";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "real";
  } else {
    static_assert(std::is_same_v<T, std::string>, "a record field is a number, a bool, text, a list or a record");
    return "text";
  }
}

template <class T>
struct Innermost {
  using type = T;
};
template <class T>
struct Innermost<std::optional<T>> : Innermost<T> {};
template <class T>
struct Innermost<std::vector<T>> : Innermost<T> {};

}  // namespace detail

/// [{"name", "type", "unit", "doc", "column", "csv"[, "fields"]}, ...] of R. "column" is the store
/// column of a field in its record's table (`prefix` before it: an inline record's fields sit in
/// its parent's row as <field>_<name>), null for a record, which has columns of its own (inline) or
/// a table of its own; "csv" says whether a CSV carries it (`csv`: R is written to one).
template <records::Record R>
std::string SchemaJson(bool csv = false, const std::string& prefix = "") {
  std::string out = "[";
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<const R&>().*member)>;
    using Inner = typename detail::Innermost<T>::type;
    if (out.size() > 1) out += ", ";
    const std::string column = records::Record<Inner> ? "null" : JsonString(prefix + (col.column ? col.column : name));
    out += fmt::format(R"({{"name": {}, "type": {}, "unit": {}, "doc": {}, "column": {}, "csv": {})", JsonString(name),
                       JsonString(detail::SchemaType<T>()), JsonString(col.unit), JsonString(col.doc), column,
                       csv && col.in_csv ? "true" : "false");
    if constexpr (records::Record<Inner>) {
      out += ", \"fields\": " + SchemaJson<Inner>(false, col.inline_record ? prefix + name + "_" : "");
    }
    out += "}";
  });
  return out + "]";
}

/// `s` with the characters Markdown would read as HTML or a table's edge escaped.
inline std::string MarkdownText(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '|' ? "\\|" : std::string(1, c);
  return out;
}

/// Markdown table rows "| `field` | type | unit | meaning |" of R, nested records' fields after
/// their field as dotted names (`diagnostics.accuracy`).
template <records::Record R>
std::string SchemaMarkdownRows(const std::string& prefix = "") {
  std::string out;
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<const R&>().*member)>;
    const std::string type = detail::SchemaType<T>();
    out += fmt::format("| `{}{}` | {} | {} | {}{} |\n", prefix, name, type, col.unit, MarkdownText(col.doc),
                       col.in_csv ? "" : " (not in the CSVs)");
    using Inner = typename detail::Innermost<T>::type;
    if constexpr (records::Record<Inner>) out += SchemaMarkdownRows<Inner>(prefix + name + ".");
  });
  return out;
}

}  // namespace mmrl::reports
