// Result records declared once. Every record of common/records.h lists its fields in a static
// `Fields(visitor)` function, as settings do (common/params.h), but by member pointer so that one
// list serves any number of instances at once:
//
//   struct PlanRecord {
//     int sweeps = 0;
//     template <class V> static void Fields(V& v) {
//       v("sweeps", &PlanRecord::sweeps, Col("Bellman backups"));
//     }
//   };
//
// A visitor is called as v(name, member pointer, Col). That one list drives the MPI wire
// (app/record_wire.cpp), the store's tables (bench/store/record_table.h: create, insert, read,
// upgrade), the comparison of a stored record with a new one (Same, below) and the records' JSON
// (reports/record_json.h) and the CSVs (reports/record_csv.h), and `mmrl schema` prints it. Member
// types: bool, int, long, std::uint64_t, double, std::string, vectors of them (and of vectors),
// and other records, alone (std::optional) or in vectors.
#pragma once

#include <cmath>
#include <concepts>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace mmrl::records {

/// What one field of a result record is for, and how the store keeps it.
struct Col {
  const char* doc = "";          ///< one line: what the field is
  const char* unit = "";         ///< SI unit or count noun, "" when dimensionless
  const char* column = nullptr;  ///< the store's column (and schema) name when it is not the field's name
  bool inline_record = false;    ///< an optional record kept as prefixed columns of its parent's row
  bool null_is_zero = false;     ///< a number missing (NULL) in an older store reads 0, not NaN
  const char* csv = nullptr;     ///< fmt format of the field in a CSV ("{:.6f}"); nullptr: the shortest exact text
  bool in_csv = true;            ///< written to the CSVs (false: derived from fields that are)

  Col() = default;
  explicit Col(const char* doc_, const char* unit_ = "") : doc(doc_), unit(unit_) {}
  /// Stored under the column `name`.
  Col Column(const char* name) const {
    Col c = *this;
    c.column = name;
    return c;
  }
  /// An optional record stored in its parent's row, its columns prefixed "<field>_".
  Col Inline() const {
    Col c = *this;
    c.inline_record = true;
    return c;
  }
  /// A number that an older store may lack (NULL): it reads as 0.
  Col OrZero() const {
    Col c = *this;
    c.null_is_zero = true;
    return c;
  }
  /// Written to a CSV with the fmt format `format` (a number's digits, "{:.17g}").
  Col Csv(const char* format) const {
    Col c = *this;
    c.csv = format;
    return c;
  }
  /// Left out of the CSVs: it follows from fields that are in them.
  Col NotInCsv() const {
    Col c = *this;
    c.in_csv = false;
    return c;
  }
};

namespace detail {
struct AnyVisitor {
  template <class M>
  void operator()(const char*, M, const Col&) {}
};
}  // namespace detail

/// A type that declares its fields (`static void Fields(V&)`).
template <class T>
concept Record = requires(detail::AnyVisitor& v) {
  T::Fields(v);
};

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// An optional record (std::optional<R> with R a Record).
template <class T>
struct IsOptionalRecord : std::false_type {};
template <class T>
struct IsOptionalRecord<std::optional<T>> : std::bool_constant<Record<T>> {};
/// A list of records (std::vector<R> with R a Record).
template <class T>
struct IsRecordList : std::false_type {};
template <class T>
struct IsRecordList<std::vector<T>> : std::bool_constant<Record<T>> {};

/// Calls f(name, member pointer, col) for every declared field of R, in declaration order.
template <Record R, class F>
void ForEachField(F&& f) {
  R::Fields(f);
}

/// Equal field by field, doubles bit for bit in value with NaN equal to NaN (as the store keeps them).
template <class T>
bool Same(const T& a, const T& b) {
  if constexpr (Record<T>) {
    bool same = true;
    ForEachField<T>([&](const char*, auto member, const Col&) { same = same && Same(a.*member, b.*member); });
    return same;
  } else if constexpr (IsVector<T>::value) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!Same(a[i], b[i])) return false;
    }
    return true;
  } else if constexpr (IsOptional<T>::value) {
    return a.has_value() == b.has_value() && (!a || Same(*a, *b));
  } else if constexpr (std::is_floating_point_v<T>) {
    return a == b || (std::isnan(a) && std::isnan(b));
  } else {
    return a == b;
  }
}

}  // namespace mmrl::records
