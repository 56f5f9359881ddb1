// A record's table in the results store, made from the record's field declaration
// (common/record_fields.h): the columns a new store creates, the columns an older store gains when
// it is upgraded (ALTER TABLE ADD COLUMN, with a default for the rows it held), the insert, and the
// read (a column an older store lacks reads as its default). A field added to a record is a column
// here with no change to the store's code.
//
// Column types: whole numbers and bools INTEGER NOT NULL, reals REAL (NaN is NULL, SQLite's rule),
// text TEXT NOT NULL, lists JSON text (store_json.h). An optional record marked Inline() is kept
// as prefixed columns of its parent's row, NULL when absent. Records inside a record (the trials
// of an agent, its diagnostics) are rows of their own tables, written by their own calls.
#pragma once

#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "bench/store/sqlite_db.h"
#include "bench/store/store_json.h"
#include "common/record_fields.h"

namespace mmrl::bench {

/// One stored column: its name and SQL type.
struct StoredColumn {
  std::string name;
  std::string type;  ///< "INTEGER NOT NULL", "REAL", "TEXT NOT NULL", or nullable "INTEGER", "TEXT"
  std::string fill;  ///< what an upgrade gives the rows already stored ("0", "''", "'[]'"; "" for NULL)
};

namespace record_table {

template <class T>
StoredColumn ColumnOf(std::string name, bool nullable) {
  if constexpr (std::is_floating_point_v<T>) {
    return {std::move(name), "REAL", ""};
  } else if constexpr (std::is_arithmetic_v<T>) {
    return nullable ? StoredColumn{std::move(name), "INTEGER", ""}
                    : StoredColumn{std::move(name), "INTEGER NOT NULL", "0"};
  } else if constexpr (std::is_same_v<T, std::string>) {
    return nullable ? StoredColumn{std::move(name), "TEXT", ""} : StoredColumn{std::move(name), "TEXT NOT NULL", "''"};
  } else {  // a list, as JSON
    return nullable ? StoredColumn{std::move(name), "TEXT", ""}
                    : StoredColumn{std::move(name), "TEXT NOT NULL", "'[]'"};
  }
}

// A field kept in a column of its record's row: not a record, a list of records or an optional one.
template <class T>
constexpr bool kColumn = !records::Record<T> && !records::IsRecordList<T>::value && !records::IsOptional<T>::value;

inline std::string NameOf(const char* field, const records::Col& c) { return c.column ? c.column : field; }

template <records::Record R>
void AddColumns(std::vector<StoredColumn>& out, const std::string& prefix, bool nullable) {
  records::ForEachField<R>([&](const char* field, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<R&>().*member)>;
    const std::string name = prefix + NameOf(field, col);
    if constexpr (records::IsOptionalRecord<T>::value) {
      if (col.inline_record) AddColumns<typename T::value_type>(out, name + "_", true);
    } else if constexpr (kColumn<T>) {
      out.push_back(ColumnOf<T>(name, nullable));
    }
  });
}

template <class T>
std::string Json(const T& v) {
  if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return json::Strings(v);
  else if constexpr (std::is_same_v<T, std::vector<int>>)
    return json::Ints(v);
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return json::Doubles(v);
  else
    return json::Matrix(v);
}

template <class T>
void FromJson(std::string_view text, T& v) {
  if constexpr (std::is_same_v<T, std::vector<std::string>>)
    v = json::ParseStrings(text);
  else if constexpr (std::is_same_v<T, std::vector<int>>)
    v = json::ParseInts(text);
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    v = json::ParseDoubles(text);
  else if constexpr (std::is_same_v<T, std::vector<std::vector<long>>>)
    v = json::ParseLongMatrix(text);
  else
    v = json::ParseDoubleMatrix(text);
}

// Binds the columns of `r` (NULLs when r is null: an absent inline record) from parameter i on.
template <records::Record R>
void BindFields(sql::Statement& s, int& i, const R* r) {
  records::ForEachField<R>([&](const char*, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<R&>().*member)>;
    if constexpr (records::IsOptionalRecord<T>::value) {
      if (col.inline_record) {
        const auto* inner = r && (r->*member) ? &*(r->*member) : nullptr;
        BindFields<typename T::value_type>(s, i, inner);
      }
    } else if constexpr (kColumn<T>) {
      const int at = i++;
      if (r == nullptr) {
        s.BindNull(at);
      } else if constexpr (std::is_floating_point_v<T>) {
        s.BindReal(at, r->*member);
      } else if constexpr (std::is_arithmetic_v<T>) {
        s.BindInt(at, static_cast<std::int64_t>(r->*member));
      } else if constexpr (std::is_same_v<T, std::string>) {
        s.BindText(at, r->*member);
      } else {
        s.BindText(at, Json(r->*member));
      }
    }
  });
}

// Reads the columns of `r` from result column i on; `where` names the table for errors.
template <records::Record R>
void ReadFields(const sql::Statement& s, int& i, R& r, const std::string& where) {
  records::ForEachField<R>([&](const char* field, auto member, const records::Col& col) {
    using T = std::remove_cvref_t<decltype(std::declval<R&>().*member)>;
    if constexpr (records::IsOptionalRecord<T>::value) {
      if (col.inline_record) {
        using Inner = typename T::value_type;
        std::vector<StoredColumn> inner;
        AddColumns<Inner>(inner, "", true);
        if (s.NullAt(i)) {  // absent: its columns are NULL
          (r.*member).reset();
          i += static_cast<int>(inner.size());
        } else {
          ReadFields(s, i, (r.*member).emplace(), where);
        }
      }
    } else if constexpr (kColumn<T>) {
      const int at = i++;
      T& v = r.*member;
      if constexpr (std::is_floating_point_v<T>) {
        v = s.NullAt(at) ? (col.null_is_zero ? 0.0 : std::numeric_limits<double>::quiet_NaN()) : s.RealAt(at);
      } else if constexpr (std::is_same_v<T, bool>) {
        v = s.IntAt(at) != 0;
      } else if constexpr (std::is_arithmetic_v<T>) {
        v = static_cast<T>(s.IntAt(at));
      } else if constexpr (std::is_same_v<T, std::string>) {
        v = s.TextAt(at);
      } else {
        try {
          FromJson(s.NullAt(at) ? std::string("[]") : s.TextAt(at), v);
        } catch (const StoreError& e) {
          throw StoreError(where + "." + NameOf(field, col) + ": " + e.what());
        }
      }
    }
  });
}

}  // namespace record_table

/// The table of record R: its key columns, then R's declared columns.
template <records::Record R>
class RecordTable {
 public:
  /// `keys`: the key columns with their SQL types ("run INTEGER NOT NULL"), in order; `constraint`:
  /// the table's PRIMARY KEY / UNIQUE clause.
  RecordTable(std::string name, std::vector<std::string> keys, std::string constraint)
      : name_(std::move(name)), keys_(std::move(keys)), constraint_(std::move(constraint)) {
    record_table::AddColumns<R>(columns_, "", false);
  }

  const std::string& Name() const { return name_; }
  /// R's columns (not the keys), in declared order.
  const std::vector<StoredColumn>& Columns() const { return columns_; }

  /// CREATE TABLE IF NOT EXISTS with the keys and every declared column.
  std::string CreateSql() const {
    std::string sql = "CREATE TABLE IF NOT EXISTS " + name_ + " (";
    for (const auto& k : keys_) sql += k + ", ";
    for (const auto& c : columns_) sql += c.name + " " + c.type + (c.fill.empty() ? "" : " DEFAULT " + c.fill) + ", ";
    return sql + constraint_ + ");";
  }

  /// Adds the declared columns a stored table lacks (an older store; in the caller's transaction);
  /// how many it added.
  int AddMissingColumns(sql::Database& db) const {
    const std::set<std::string> have = StoredColumnNames(db);
    if (have.empty()) return 0;  // no such table
    int added = 0;
    for (const auto& c : columns_) {
      if (have.count(c.name)) continue;
      db.Exec("ALTER TABLE " + name_ + " ADD COLUMN " + c.name + " " + c.type +
              (c.fill.empty() ? "" : " DEFAULT " + c.fill) + ";");
      ++added;
    }
    return added;
  }

  /// "INSERT [OR REPLACE] INTO name (keys..., columns...) VALUES (?1, ...)": the caller binds the
  /// keys to ?1..?k, then Bind(statement, k + 1, record).
  std::string InsertSql(const std::vector<std::string>& key_names, bool replace = false) const {
    std::string names, values;
    int i = 0;
    const auto add = [&](const std::string& name) {
      names += (i ? ", " : "") + name;
      values += (i ? ", ?" : "?") + std::to_string(i + 1);
      ++i;
    };
    for (const auto& k : key_names) add(k);
    for (const auto& c : columns_) add(c.name);
    return std::string("INSERT ") + (replace ? "OR REPLACE " : "") + "INTO " + name_ + " (" + names + ") VALUES (" +
           values + ")";
  }

  /// Binds every declared column of `r` from parameter `first` on.
  void Bind(sql::Statement& s, int first, const R& r) const {
    int i = first;
    record_table::BindFields(s, i, &r);
  }

  /// "c1, c2, ..." selecting every declared column in declared order; one an older store lacks
  /// is selected as NULL, and reads as its default (0, "", an empty list; reals by their Col).
  std::string SelectList(sql::Database& db) const {
    const std::set<std::string> have = StoredColumnNames(db);
    std::string out;
    for (const auto& c : columns_) {
      out += (out.empty() ? "" : ", ") + (have.count(c.name) ? c.name : "NULL AS " + c.name);
    }
    return out;
  }

  /// Reads every declared column from result column `first` on (as SelectList selected them).
  void Read(const sql::Statement& s, int first, R& r) const {
    int i = first;
    record_table::ReadFields(s, i, r, name_);
  }

 private:
  std::set<std::string> StoredColumnNames(sql::Database& db) const {
    auto s = db.Prepare("SELECT name FROM pragma_table_info(?1)");
    s.BindText(1, name_);
    std::set<std::string> out;
    while (s.Step()) out.insert(s.TextAt(0));
    return out;
  }

  std::string name_;
  std::vector<std::string> keys_;
  std::string constraint_;
  std::vector<StoredColumn> columns_;
};

}  // namespace mmrl::bench
