// A result record as a JSON object, made from its field declaration (common/record_fields.h): keys
// are the field names, in declared order; whole numbers and bools as they are, reals by the
// shortest text that reads back to the same double (NaN and infinities as null, JSON has none),
// lists as arrays, optional records as objects or null. A field added to a record is in the JSON
// a report writes (summary.json) with no change here.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include <fmt/format.h>

#include "common/record_fields.h"

namespace mmrl::reports {

/// `s` as a JSON string literal (quotes, escapes).
std::string JsonString(const std::string& s);

/// Any declared record or field type as JSON. `skip`: a field left out ("" for none).
template <class T>
std::string ToJson(const T& v, const std::string& skip = "") {
  if constexpr (records::Record<T>) {
    std::string out = "{";
    records::ForEachField<T>([&](const char* name, auto member, const records::Col&) {
      if (name == skip) return;
      if (out.size() > 1) out += ", ";
      out += JsonString(name);
      out += ": ";
      out += ToJson(v.*member);
    });
    return out + "}";
  } else if constexpr (records::IsVector<T>::value) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) out += ", ";
      out += ToJson(static_cast<typename T::value_type>(v[i]));
    }
    return out + "]";
  } else if constexpr (records::IsOptional<T>::value) {
    return v ? ToJson(*v) : std::string("null");
  } else if constexpr (std::is_same_v<T, std::string>) {
    return JsonString(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v) ? fmt::format("{}", v) : std::string("null");
  } else {
    return fmt::format("{}", v);
  }
}

}  // namespace mmrl::reports
