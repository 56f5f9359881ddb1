// CSV of declared records (common/record_fields.h): the header is the fields' names and a row
// their values, in declaration order, each as its Col says (Col::Csv: the format; NotInCsv: left
// out). Bools are 0 and 1, text is quoted only when it holds a comma, a quote or a newline, and a
// vector of numbers spreads over the columns the caller names (`gates` -> gate_stop, gate_left,
// ...; an element past the vector's end is 0; none named: no columns). What trials.csv, figure_trace.csv and the store
// export write, so a field added to a record reaches them by its declaration.
#pragma once

#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/record_fields.h"

namespace mmrl::reports {

/// Columns a vector field spreads over, by field name.
using CsvSpread = std::map<std::string, std::vector<std::string>>;

/// `s` as one CSV field (RFC 4180 quoting when needed).
inline std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace detail {

template <class T>
std::string CsvValue(const T& v, const records::Col& col) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "1" : "0";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return CsvText(v);
  } else {
    static_assert(std::is_arithmetic_v<T>, "a CSV field is a number, a bool, text or a vector of numbers");
    return col.csv ? fmt::format(fmt::runtime(col.csv), v) : fmt::format("{}", v);
  }
}

}  // namespace detail

/// The header of R's CSV columns (no newline), vector fields spread over `spread`'s names.
template <records::Record R>
std::string CsvHeader(const CsvSpread& spread = {}) {
  std::string out;
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    if (!col.in_csv) return;
    using T = std::remove_cvref_t<decltype(std::declval<const R&>().*member)>;
    if constexpr (records::IsVector<T>::value) {
      const auto it = spread.find(name);
      if (it == spread.end()) return;  // no columns named for it
      for (const auto& column : it->second) out += (out.empty() ? "" : ",") + column;
    } else {
      out += (out.empty() ? "" : ",") + std::string(name);
    }
  });
  return out;
}

/// One CSV row of `r` (no newline), in CsvHeader's columns.
template <records::Record R>
std::string CsvRow(const R& r, const CsvSpread& spread = {}) {
  std::string out;
  bool first = true;
  const auto add = [&](const std::string& field) {
    if (!first) out += ',';
    out += field;
    first = false;
  };
  records::ForEachField<R>([&](const char* name, auto member, const records::Col& col) {
    if (!col.in_csv) return;
    using T = std::remove_cvref_t<decltype(r.*member)>;
    if constexpr (records::IsVector<T>::value) {
      if constexpr (std::is_arithmetic_v<typename T::value_type>) {
        const auto it = spread.find(name);
        const std::size_t columns = it == spread.end() ? 0 : it->second.size();
        const T& values = r.*member;
        for (std::size_t i = 0; i < columns; ++i) {
          add(detail::CsvValue(i < values.size() ? values[i] : typename T::value_type{}, col));
        }
      } else {
        static_assert(!sizeof(T), "only vectors of numbers spread over CSV columns");
      }
    } else {
      add(detail::CsvValue(r.*member, col));
    }
  });
  return out;
}

}  // namespace mmrl::reports
