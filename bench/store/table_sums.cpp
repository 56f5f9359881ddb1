#include "bench/store/table_sums.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "bench/store/trial_sums.h"

namespace mmrl::bench::sums {

const char* const kCreateSql = R"sql(
CREATE TABLE IF NOT EXISTS row_sums (run INTEGER NOT NULL, tbl TEXT NOT NULL, point INTEGER NOT NULL,
  learn_seed INTEGER NOT NULL, rows INTEGER NOT NULL, checksum TEXT NOT NULL, PRIMARY KEY (run, tbl, point, learn_seed));
)sql";

namespace {

// A summed table: the column holding the run's id, and its scope's columns ("-1": none).
struct Summed {
  const char* name;
  const char* run;
  const char* point;
  const char* seed;
  bool blob;  ///< its rows hold large blobs (verified where they are read)
};

constexpr Summed kTables[] = {
    {"runs", "id", "-1", "-1", false},
    {"points", "run", "-1", "-1", false},
    {"contrasts", "run", "-1", "-1", false},
    {"run_info", "run", "-1", "-1", false},
    {"learn_seeds", "run", "point", "learn_seed", false},
    {"plans", "run", "point", "learn_seed", false},
    {"agents", "run", "point", "learn_seed", false},
    {"diagnostics", "run", "point", "learn_seed", false},
    {"latencies", "run", "point", "learn_seed", false},
    {"stops", "run", "point", "learn_seed", false},
    {"self_assignments", "run", "point", "learn_seed", false},
    {"units", "run", "point", "learn_seed", false},
    {"traces", "run", "point", "learn_seed", false},
    {"models", "run", "point", "learn_seed", true},
};

const Summed& Find(const std::string& table) {
  for (const auto& t : kTables) {
    if (table == t.name) return t;
  }
  throw std::invalid_argument("sums: table " + table + " is not summed");
}

bool HasTable(sql::Database& db, const char* name) {
  auto s = db.Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?1");
  s.BindText(1, name);
  s.Step();
  return s.IntAt(0) != 0;
}

void Mix(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
}

// Blobs in 8-byte words (a model is megabytes): the same FNV step per word.
void MixWords(std::uint64_t& h, std::string_view bytes) {
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  Mix(h, bytes.data() + i, bytes.size() - i);
}

// One row's hash over its columns from `first` on, in name order, the run's id column left out.
std::uint64_t RowHash(const sql::Statement& s, int first, const std::vector<std::pair<std::string, int>>& order) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& [name, col] : order) {
    const int c = first + col;
    const int type = s.TypeAt(c);
    Mix(h, name.data(), name.size() + 1);
    Mix(h, &type, sizeof type);
    if (type == SQLITE_INTEGER) {
      const std::int64_t v = s.IntAt(c);
      Mix(h, &v, sizeof v);
    } else if (type == SQLITE_FLOAT) {
      double v = s.RealAt(c);
      if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
      Mix(h, &v, sizeof v);
    } else if (type != SQLITE_NULL) {
      const std::string_view b = s.BytesAt(c);
      const std::uint64_t n = b.size();
      Mix(h, &n, sizeof n);
      MixWords(h, b);
    }
  }
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

using Scope = std::pair<std::int64_t, std::int64_t>;  // (point, learn seed)
using Sums = std::map<Scope, std::pair<std::int64_t, std::uint64_t>>;

// The sums of the table's rows of `run`, by scope (only `only` when given).
// With `agent`, only that agent's rows of the scope (a table with an agent column).
Sums Compute(sql::Database& db, const Summed& t, std::int64_t run, const Scope* only,
             const std::string* agent = nullptr) {
  std::string sql = fmt::format("SELECT {}, {}, * FROM {} WHERE {} = ?1", t.point, t.seed, t.name, t.run);
  if (only) sql += fmt::format(" AND {} = ?2 AND {} = ?3", t.point, t.seed);
  if (agent) sql += " AND agent = ?4";
  auto s = db.Prepare(sql);
  s.BindInt(1, run);
  if (only) s.BindInt(2, only->first).BindInt(3, only->second);
  if (agent) s.BindText(4, *agent);
  Sums out;
  std::vector<std::pair<std::string, int>> order;
  bool named = false;
  while (s.Step()) {
    if (!named) {
      for (int c = 2; c < s.ColumnCount(); ++c) {
        const std::string name = s.ColumnName(c);
        if (name != t.run) order.emplace_back(name, c - 2);
      }
      std::sort(order.begin(), order.end());
      named = true;
    }
    auto& [rows, sum] = out[{s.IntAt(0), s.IntAt(1)}];
    ++rows;
    sum += RowHash(s, 2, order);
  }
  return out;
}

void Store(sql::Database& db, const Summed& t, std::int64_t run, const Scope& scope,
           const std::pair<std::int64_t, std::uint64_t>* value) {
  if (!value) {
    auto del = db.Prepare("DELETE FROM row_sums WHERE run = ?1 AND tbl = ?2 AND point = ?3 AND learn_seed = ?4");
    del.BindInt(1, run).BindText(2, t.name).BindInt(3, scope.first).BindInt(4, scope.second).Run();
    return;
  }
  auto put = db.Prepare(
      "INSERT OR REPLACE INTO row_sums (run, tbl, point, learn_seed, rows, checksum) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  put.BindInt(1, run).BindText(2, t.name).BindInt(3, scope.first).BindInt(4, scope.second);
  put.BindInt(5, value->first).BindText(6, SumHex(value->second)).Run();
}

Sums Stored(sql::Database& db, const Summed& t, std::int64_t run, const Scope* only, const std::string& path) {
  std::string sql = "SELECT point, learn_seed, rows, checksum FROM row_sums WHERE run = ?1 AND tbl = ?2";
  if (only) sql += " AND point = ?3 AND learn_seed = ?4";
  auto s = db.Prepare(sql);
  s.BindInt(1, run).BindText(2, t.name);
  if (only) s.BindInt(3, only->first).BindInt(4, only->second);
  Sums out;
  while (s.Step()) out[{s.IntAt(0), s.IntAt(1)}] = {s.IntAt(2), ParseHex(s.TextAt(3), path + ": row_sums.checksum")};
  return out;
}

std::string ScopeText(const Summed& t, const Scope& scope) {
  if (std::string(t.seed) != "-1") return fmt::format(", point {}, learning seed {}", scope.first, scope.second);
  return "";
}

void Compare(sql::Database& db, const Summed& t, std::int64_t run, const Scope* only) {
  const Sums have = Compute(db, t, run, only), want = Stored(db, t, run, only, db.Path());
  for (const auto& [scope, sum] : have) {
    const auto w = want.find(scope);
    if (w == want.end() || w->second != sum) {
      throw StoreError(fmt::format(
          "{}: table {}{}: its rows were changed behind mmrl's back ({} rows now, {} when written, checksum {}); "
          "the store cannot be trusted: rerun its command into a new store",
          db.Path(), t.name, ScopeText(t, scope), sum.first, w == want.end() ? 0 : w->second.first,
          w == want.end() ? "absent" : "differs"));
    }
  }
  for (const auto& [scope, sum] : want) {
    if (!have.count(scope)) {
      throw StoreError(
          fmt::format("{}: table {}{}: its {} rows were deleted behind mmrl's back; the store cannot be "
                      "trusted: rerun its command into a new store",
                      db.Path(), t.name, ScopeText(t, scope), sum.first));
    }
  }
}

}  // namespace

void Resum(sql::Database& db, std::int64_t run, const std::string& table, int point, int learn_seed) {
  const Summed& t = Find(table);
  if (!HasTable(db, "row_sums") || !HasTable(db, t.name)) return;
  const Scope scope{std::string(t.point) == "-1" ? -1 : point, std::string(t.seed) == "-1" ? -1 : learn_seed};
  const Sums sums = Compute(db, t, run, &scope);
  const auto at = sums.find(scope);
  Store(db, t, run, scope, at == sums.end() ? nullptr : &at->second);
}

void AddAgentRows(sql::Database& db, std::int64_t run, const std::string& table, int point, int learn_seed,
                  const std::string& agent) {
  const Summed& t = Find(table);
  if (!HasTable(db, "row_sums") || !HasTable(db, t.name)) return;
  const Scope scope{point, learn_seed};
  const Sums added = Compute(db, t, run, &scope, &agent);
  const auto a = added.find(scope);
  if (a == added.end()) return;  // no rows: the scope's sum is unchanged
  const Sums stored = Stored(db, t, run, &scope, db.Path());
  const auto s = stored.find(scope);
  std::pair<std::int64_t, std::uint64_t> sum =
      s == stored.end() ? std::make_pair(std::int64_t{0}, std::uint64_t{0}) : s->second;
  sum.first += a->second.first;
  sum.second += a->second.second;  // mod 2^64, as Compute sums
  Store(db, t, run, scope, &sum);
}

void ResumAll(sql::Database& db, std::int64_t run) {
  std::vector<std::int64_t> runs;
  if (run >= 0) {
    runs.push_back(run);
  } else {
    auto s = db.Prepare("SELECT id FROM runs");
    while (s.Step()) runs.push_back(s.IntAt(0));
  }
  for (const std::int64_t r : runs) {
    auto clear = db.Prepare("DELETE FROM row_sums WHERE run = ?1");
    clear.BindInt(1, r).Run();
    for (const auto& t : kTables) {
      if (!HasTable(db, t.name)) continue;
      for (const auto& [scope, sum] : Compute(db, t, r, nullptr)) Store(db, t, r, scope, &sum);
    }
  }
}

void Verify(sql::Database& db, std::int64_t run, bool blobs) {
  if (!HasTable(db, "row_sums")) return;
  // One snapshot for every table and its sums, while a writer may commit (a savepoint opens a
  // read transaction outside one, and nests inside the caller's).
  db.Exec("SAVEPOINT verify_sums");
  try {
    for (const auto& t : kTables) {
      if ((t.blob && !blobs) || !HasTable(db, t.name)) continue;
      Compare(db, t, run, nullptr);
    }
  } catch (...) {
    db.Exec("RELEASE verify_sums");
    throw;
  }
  db.Exec("RELEASE verify_sums");
}

void VerifyScope(sql::Database& db, std::int64_t run, const std::string& table, int point, int learn_seed) {
  const Summed& t = Find(table);
  if (!HasTable(db, "row_sums") || !HasTable(db, t.name)) return;
  const Scope scope{point, learn_seed};
  Compare(db, t, run, &scope);
}

}  // namespace mmrl::bench::sums
