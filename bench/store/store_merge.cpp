#include "bench/store/store_merge.h"

#include "bench/store/table_sums.h"
#include "bench/store/trial_sums.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "bench/store/result_store.h"
#include "bench/store/sqlite_db.h"

namespace mmrl::bench {
namespace {

struct Shard {
  std::string path;
  RunIdentity identity;
  std::int64_t run = 0;
  int index = 0, count = 0;
  bool ended = false;
  std::set<std::tuple<int, int, std::string>> units;          ///< (point, learning seed, agent) with trials
  std::map<std::pair<int, std::string>, std::size_t> models;  ///< (learning seed, key) -> hash of the bytes (point -1)
};

// A whole number of at most 6 digits, or -1.
int Number(const std::string& s) {
  if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoi(s);
}

// The shard's run, read on a read-only connection.
Shard ReadShard(const std::string& path) {
  ResultStore::Verify(path);
  struct stat st {};
  const bool wal = stat((path + "-wal").c_str(), &st) == 0;  // as CheckStore: immutable unless a writer left a -wal
  sql::Database db(path, wal ? sql::Database::Mode::kReadOnly : sql::Database::Mode::kImmutable);
  Shard s;
  s.path = path;
  auto runs = db.Prepare(
      "SELECT id, name, config_path, config_dump, config_hash, sweep_text, revision, base_seed, "
      "ended IS NOT NULL FROM runs ORDER BY id");
  if (!runs.Step()) throw StoreError(path + ": holds no run");
  s.run = runs.IntAt(0);
  s.identity = {runs.TextAt(1),
                runs.TextAt(2),
                runs.TextAt(3),
                ParseHex(runs.TextAt(4), path + ": config_hash"),
                runs.TextAt(5),
                runs.TextAt(6),
                static_cast<std::uint64_t>(runs.IntAt(7))};
  s.ended = runs.IntAt(8) != 0;
  if (runs.Step()) throw StoreError(path + ": holds several runs; a shard's store holds one (its --db)");
  auto has = db.Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'run_info'");
  has.Step();
  std::string shard;
  if (has.IntAt(0) != 0) {
    auto info = db.Prepare("SELECT value FROM run_info WHERE run = ?1 AND key = 'shard'");
    info.BindInt(1, s.run);
    if (info.Step()) shard = info.TextAt(0);
  }
  const std::size_t slash = shard.find('/');
  if (slash == std::string::npos)
    throw StoreError(path + ": not a shard's store (its run was not made with --shard i/N)");
  s.index = Number(shard.substr(0, slash));
  s.count = Number(shard.substr(slash + 1));
  if (s.index < 0 || s.count < 1 || s.index >= s.count) {
    throw StoreError(path + ": run_info has shard = '" + shard +
                     "', expected i/N with 0 <= i < N: not written by mmrl");
  }
  auto models = db.Prepare("SELECT learn_seed, key, blob FROM models WHERE run = ?1 AND point = -1");
  models.BindInt(1, s.run);
  while (models.Step())
    s.models[{static_cast<int>(models.IntAt(0)), models.TextAt(1)}] = std::hash<std::string>{}(models.BlobAt(2));
  auto units = db.Prepare("SELECT DISTINCT point, learn_seed, agent FROM trials WHERE run = ?1");
  units.BindInt(1, s.run);
  while (units.Step())
    s.units.emplace(static_cast<int>(units.IntAt(0)), static_cast<int>(units.IntAt(1)), units.TextAt(2));
  return s;
}

// Every row the merge would copy, verified against the checksums written with it: the trials
// unit by unit, every other table (models too) scope by scope. After the checks of what the
// shards are (so a shard of another run is named as such), before anything is written.
void VerifyShard(const Shard& s) {
  {
    struct stat st {};
    const bool wal = stat((s.path + "-wal").c_str(), &st) == 0;
    sql::Database db(s.path, wal ? sql::Database::Mode::kReadOnly : sql::Database::Mode::kImmutable);
    sums::Verify(db, s.run, /*blobs=*/true);
  }
  const ResultStore store = ResultStore::OpenExisting(s.path, s.identity.name);
  for (const auto& [point, seed, agent] : s.units) store.VerifyTrials(point, seed, agent);
}

std::string Name(const Shard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count) + " (" + s.path + ")";
}

void CheckSameRun(const Shard& first, const Shard& s) {
  const RunIdentity &a = first.identity, &b = s.identity;
  std::string why;
  if (a.name != b.name) why += "run name '" + a.name + "' -> '" + b.name + "'\n";
  if (const std::string keys = DiffConfigDumps(a.config_dump, b.config_dump); !keys.empty())
    why += "config keys:\n" + keys;
  if (a.sweep_text != b.sweep_text) why += "sweep '" + a.sweep_text + "' -> '" + b.sweep_text + "'\n";
  if (a.base_seed != b.base_seed)
    why += "seed " + std::to_string(a.base_seed) + " -> " + std::to_string(b.base_seed) + "\n";
  if (a.revision != b.revision) why += "build revision " + a.revision + " -> " + b.revision + "\n";
  if (first.count != s.count)
    why += "shard count " + std::to_string(first.count) + " -> " + std::to_string(s.count) + "\n";
  if (!why.empty())
    throw StoreError("cannot merge " + s.path + " with " + first.path + ": not shards of one run:\n" + why);
}

}  // namespace

MergeSummary MergeShards(const std::string& target, const std::vector<std::string>& paths) {
  if (paths.empty()) throw StoreError("merge: no shard stores given");
  namespace fs = std::filesystem;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::exists(target) && fs::equivalent(target, p, ec)) {
      throw StoreError("merge: the target store " + target + " is one of the shards (" + p +
                       "): name a new file with --db");
    }
  }
  std::vector<Shard> shards;
  for (const auto& p : paths) shards.push_back(ReadShard(p));
  const Shard& first = shards.front();
  std::map<int, const Shard*> by_index;
  for (const Shard& s : shards) {
    CheckSameRun(first, s);
    if (!s.ended)
      throw StoreError("merge: shard " + Name(s) + " is not finished: run its command again to complete it");
    if (auto [it, fresh] = by_index.emplace(s.index, &s); !fresh) {
      throw StoreError("merge: shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                       " given twice: " + it->second->path + " and " + s.path);
    }
  }
  std::string missing;
  for (int i = 0; i < first.count; ++i) {
    if (!by_index.count(i))
      missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(first.count);
  }
  if (!missing.empty())
    throw StoreError("merge: missing shard(s) " + missing + " of run '" + first.identity.name + "'");
  std::map<std::tuple<int, int, std::string>, const Shard*> owner;
  for (const Shard& s : shards) {
    for (const auto& u : s.units) {
      if (auto [it, fresh] = owner.emplace(u, &s); !fresh) {
        throw StoreError("merge: shards " + Name(*it->second) + " and " + Name(s) + " overlap: both hold point " +
                         std::to_string(std::get<0>(u)) + ", learning seed " + std::to_string(std::get<1>(u)) +
                         ", agent " + std::get<2>(u));
      }
    }
  }

  std::map<std::pair<int, std::string>, const Shard*> model_of;  // explorations two shards both made: the same bytes
  for (const Shard& s : shards) {
    for (const auto& [key, hash] : s.models) {
      const auto [it, fresh] = model_of.emplace(key, &s);
      if (!fresh && it->second->models.at(key) != hash) {
        throw StoreError("merge: shards " + Name(*it->second) + " and " + Name(s) + " hold different bytes for '" +
                         key.second + "' of learning seed " + std::to_string(key.first) +
                         ": not the same build or config");
      }
    }
  }

  for (const Shard& s : shards) VerifyShard(s);
  ResultStore store = ResultStore::Open(target, first.identity);
  const std::map<std::string, std::string> info = store.ReadRunInfo();
  if (info.count("shards") && info.at("shards") != std::to_string(first.count)) {
    throw StoreError("merge: " + target + " holds a merge of " + info.at("shards") + " shards of run '" +
                     first.identity.name + "', these are " + std::to_string(first.count) + ": merge into a new file");
  }
  const std::string done = info.count("merged_shards") ? info.at("merged_shards") : "";
  MergeSummary out{first.identity.name, first.count, 0, static_cast<long>(owner.size())};
  std::string merged = done;
  for (const Shard& s : shards) {
    const std::string name = "[" + std::to_string(s.index) + "]";
    if (done.find(name) != std::string::npos) continue;  // merged before
    store.CopyRunFrom(s.path, s.run);
    merged += name;
    store.WriteRunInfo("merged_shards", merged);
    ++out.merged;
  }
  store.WriteRunInfo("shards", std::to_string(first.count));
  if (!store.Ended()) store.MarkEnded();
  return out;
}

}  // namespace mmrl::bench
