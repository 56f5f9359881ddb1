// Writing and reading the result records of a run: one transaction per call. Results (trials,
// diagnostics, models) are compared with what is stored: identical is a no-op, different an error.
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "bench/store/result_store.h"
#include "bench/store/store_json.h"
#include "bench/store/store_tables.h"
#include "bench/store/table_sums.h"
#include "bench/store/trial_sums.h"

namespace mmrl::bench {
namespace {

using records::DiagnosticsRecord;
using records::TrialRecord;

std::string Where(int point, int learn_seed, const std::string& agent) {
  return "point " + std::to_string(point) + ", learn seed " + std::to_string(learn_seed) +
         (agent.empty() ? "" : ", agent '" + agent + "'");
}

// Field by field as declared (common/record_fields.h): doubles bit for bit in value, NaN equal to
// NaN (both are stored as NULL).
using records::Same;

// Binds (run, point, learn_seed) to ?1..?3, and the agent to ?4 when given.
void BindKey(sql::Statement& s, std::int64_t run, int point, int learn_seed, const std::string* agent = nullptr) {
  s.BindInt(1, run).BindInt(2, point).BindInt(3, learn_seed);
  if (agent) s.BindText(4, *agent);
}

constexpr const char* kKey = "run = ?1 AND point = ?2 AND learn_seed = ?3";
constexpr const char* kAgentKey = "run = ?1 AND point = ?2 AND learn_seed = ?3 AND agent = ?4";

}  // namespace

void ResultStore::WritePointSetup(int point, const records::RunRecord& r) {
  sql::Transaction t(*db_);
  auto s = db_->Prepare(
      "UPDATE points SET threads = ?3, field_width = ?4, field_length = ?5, control_period = ?6, behaviours = ?7, "
      "modules = ?8, module_of_behaviour = ?9, figure_agent = ?10, figure_trial = ?11, explore_seconds = ?12, "
      "plan_seconds = ?13, eval_seconds = ?14, total_seconds = ?15 WHERE run = ?1 AND point_index = ?2");
  s.BindInt(1, run_).BindInt(2, point).BindInt(3, r.threads).BindReal(4, r.field_width).BindReal(5, r.field_length);
  s.BindReal(6, r.control_period).BindText(7, json::Strings(r.behaviours)).BindText(8, json::Strings(r.modules));
  s.BindText(9, json::Ints(r.module_of_behaviour)).BindText(10, r.figure_agent).BindInt(11, r.figure_trial);
  s.BindReal(12, r.explore_seconds)
      .BindReal(13, r.plan_seconds)
      .BindReal(14, r.eval_seconds)
      .BindReal(15, r.total_seconds);
  s.Run();
  if (db_->Changes() != 1)
    throw std::invalid_argument("WritePointSetup: point " + std::to_string(point) + " is not recorded (WritePoint)");
  auto clear = db_->Prepare("DELETE FROM contrasts WHERE run = ?1 AND point = ?2");
  clear.BindInt(1, run_).BindInt(2, point).Run();
  const auto& contrasts = tables::Contrasts();
  auto add = db_->Prepare(contrasts.InsertSql({"run", "point", "contrast_index"}));
  for (std::size_t i = 0; i < r.contrasts.size(); ++i) {
    add.BindInt(1, run_).BindInt(2, point).BindInt(3, static_cast<std::int64_t>(i));
    contrasts.Bind(add, 4, r.contrasts[i]);
    add.Run();
  }
  sums::Resum(*db_, run_, "points");
  sums::Resum(*db_, run_, "contrasts");
  t.Commit();
}

void ResultStore::WriteLearnSeed(int point, const records::LearnSeedRecord& seed) {
  // One transaction, the self-assignment row first: a learn-seed row means everything of it is stored.
  sql::Transaction t(*db_);
  if (const auto& a = seed.self_assignment) {
    if (!has_self_) throw StoreError(db_->Path() + ": an older store opened to read has no self_assignments table");
    const auto& self = tables::SelfAssignments();
    auto w = db_->Prepare(self.InsertSql({"run", "point", "learn_seed"}, true));
    BindKey(w, run_, point, seed.index);
    self.Bind(w, 4, *a);
    w.Run();
  }
  const auto& seeds = tables::LearnSeeds();
  auto s = db_->Prepare(seeds.InsertSql({"run", "point"}, true));
  s.BindInt(1, run_).BindInt(2, point);
  seeds.Bind(s, 3, seed);
  s.Run();
  sums::Resum(*db_, run_, "learn_seeds", point, seed.index);
  sums::Resum(*db_, run_, "self_assignments", point, seed.index);
  t.Commit();
}

void ResultStore::WritePlans(int point, int learn_seed, const std::vector<records::PlanRecord>& plans) {
  sql::Transaction t(*db_);
  auto clear = db_->Prepare(std::string("DELETE FROM plans WHERE ") + kKey);
  BindKey(clear, run_, point, learn_seed);
  clear.Run();
  const auto& table = tables::Plans();
  auto add = db_->Prepare(table.InsertSql({"run", "point", "learn_seed", "module_index"}));
  for (std::size_t i = 0; i < plans.size(); ++i) {
    BindKey(add, run_, point, learn_seed);
    add.BindInt(4, static_cast<std::int64_t>(i));
    table.Bind(add, 5, plans[i]);
    add.Run();
  }
  sums::Resum(*db_, run_, "plans", point, learn_seed);
  t.Commit();
}

void ResultStore::WriteAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& a) {
  if (agent_index < 0) throw std::invalid_argument("WriteAgent: agent_index must be >= 0");
  sql::Transaction t(*db_);
  auto find = db_->Prepare(std::string("SELECT agent FROM agents WHERE ") + kKey + " AND agent_index = ?4");
  BindKey(find, run_, point, learn_seed);
  find.BindInt(4, agent_index);
  if (find.Step() && find.TextAt(0) != a.name) {
    throw StoreError(db_->Path() + ": " + Where(point, learn_seed, "") + ": agent " + std::to_string(agent_index) +
                     " is stored as '" + find.TextAt(0) + "', not '" + a.name + "'");
  }
  const auto& agents = tables::Agents();
  auto s = db_->Prepare(agents.InsertSql({"run", "point", "learn_seed", "agent_index"}, true));
  BindKey(s, run_, point, learn_seed);
  s.BindInt(4, agent_index);
  agents.Bind(s, 5, a);
  s.Run();
  sums::Resum(*db_, run_, "agents", point, learn_seed);
  t.Commit();
}

void ResultStore::RequireAgent(int point, int learn_seed, const std::string& agent) const {
  auto s = db_->Prepare(std::string("SELECT 1 FROM agents WHERE ") + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  if (!s.Step()) {
    throw std::invalid_argument(Where(point, learn_seed, agent) + " is not recorded: call WriteAgent first");
  }
}

void ResultStore::WriteTrials(int point, int learn_seed, const std::string& agent, int first_trial,
                              std::span<const TrialRecord> trials) {
  if (first_trial < 0) throw std::invalid_argument("WriteTrials: first_trial must be >= 0");
  sql::Transaction t(*db_);
  RequireAgent(point, learn_seed, agent);
  const int end = first_trial + static_cast<int>(trials.size());
  const auto& table = tables::Trials();
  std::map<int, TrialRecord> stored;
  {
    auto old = db_->Prepare("SELECT trial_index, " + table.SelectList(*db_) + " FROM trials WHERE " + kAgentKey +
                            " AND trial_index >= ?5 AND trial_index < ?6");
    BindKey(old, run_, point, learn_seed, &agent);
    old.BindInt(5, first_trial).BindInt(6, end);
    while (old.Step()) table.Read(old, 1, stored[static_cast<int>(old.IntAt(0))]);
  }
  auto add = db_->Prepare(table.InsertSql({"run", "point", "learn_seed", "agent", "trial_index"}));
  std::uint64_t sum = 0;
  std::int64_t added = 0;
  for (int i = first_trial; i < end; ++i) {
    const TrialRecord& r = trials[static_cast<std::size_t>(i - first_trial)];
    const auto it = stored.find(i);
    if (it != stored.end()) {
      if (!Same(it->second, r)) {
        throw StoreError(db_->Path() + ": " + Where(point, learn_seed, agent) + ": trial " + std::to_string(i) +
                         " is stored with different content (seed, outcome or measures); refusing to overwrite");
      }
      continue;
    }
    BindKey(add, run_, point, learn_seed, &agent);
    add.BindInt(5, i);
    table.Bind(add, 6, r);
    add.Run();
    sum += TrialRowHash(i, r);
    ++added;
  }
  if (added > 0) {  // the unit's checksum, in the transaction of its rows
    const auto [rows, old] = StoredSum(point, learn_seed, agent).value_or(std::pair<std::int64_t, std::uint64_t>{0, 0});
    auto put = db_->Prepare(
        "INSERT OR REPLACE INTO trial_sums (run, point, learn_seed, agent, trials, checksum) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    BindKey(put, run_, point, learn_seed, &agent);
    put.BindInt(5, rows + added).BindText(6, SumHex(old + sum)).Run();
  }
  t.Commit();
}

std::optional<std::pair<std::int64_t, std::uint64_t>> ResultStore::StoredSum(int point, int learn_seed,
                                                                             const std::string& agent) const {
  auto s = db_->Prepare(std::string("SELECT trials, checksum FROM trial_sums WHERE ") + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  if (!s.Step()) return std::nullopt;
  return std::pair<std::int64_t, std::uint64_t>{
      s.IntAt(0), ParseHex(s.TextAt(1), db_->Path() + ": " + Where(point, learn_seed, agent) + ": trial checksum")};
}

void ResultStore::SumTrials(int point, int learn_seed, const std::string& agent, std::int64_t& rows,
                            std::uint64_t& sum) const {
  const auto& table = tables::Trials();
  auto s = db_->Prepare("SELECT trial_index, " + table.SelectList(*db_) + " FROM trials WHERE " + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  rows = 0;
  sum = 0;
  while (s.Step()) {
    TrialRecord r;
    table.Read(s, 1, r);
    sum += TrialRowHash(static_cast<int>(s.IntAt(0)), r);
    ++rows;
  }
}

void ResultStore::VerifyTrials(int point, int learn_seed, const std::string& agent) const {
  if (!has_sums_) return;  // a store of schema 3 or older, read as it is: written before checksums
  std::int64_t rows = 0;
  std::uint64_t sum = 0;
  SumTrials(point, learn_seed, agent, rows, sum);
  const auto stored = StoredSum(point, learn_seed, agent);
  if (!stored && rows == 0) return;
  if (!stored || stored->first != rows || stored->second != sum) {
    throw StoreError(fmt::format(
        "{}: {}: its {} trial rows do not match the checksum written with them ({}); the store was changed behind "
        "mmrl's "
        "back, and nothing is reported from it (rerun the unit into a fresh store)",
        db_->Path(), Where(point, learn_seed, agent), rows,
        stored ? fmt::format("{} rows, sum {}; now sum {}", stored->first, SumHex(stored->second), SumHex(sum))
               : "none stored"));
  }
}

int ResultStore::TrialsDone(int point, int learn_seed, const std::string& agent) const {
  auto s = db_->Prepare(std::string("SELECT trial_index FROM trials WHERE ") + kAgentKey + " ORDER BY trial_index");
  BindKey(s, run_, point, learn_seed, &agent);
  int n = 0;
  while (s.Step() && s.IntAt(0) == n) ++n;
  return n;
}

int ResultStore::StoredTrials(int point, int learn_seed, const std::string& agent) const {
  auto s = db_->Prepare(std::string("SELECT count(*) FROM trials WHERE ") + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  s.Step();
  return static_cast<int>(s.IntAt(0));
}

std::vector<TrialCount> ResultStore::TrialCounts() const {
  auto s = db_->Prepare(
      "SELECT point, learn_seed, agent FROM agents WHERE run = ?1 ORDER BY point, learn_seed, agent_index");
  s.BindInt(1, run_);
  std::vector<TrialCount> out;
  while (s.Step()) out.push_back({static_cast<int>(s.IntAt(0)), static_cast<int>(s.IntAt(1)), s.TextAt(2), 0});
  for (auto& c : out) c.done = TrialsDone(c.point, c.learn_seed, c.agent);
  return out;
}

std::vector<TrialCount> ResultStore::TracedTrials() const {
  auto s = db_->Prepare(
      "SELECT point, learn_seed, agent, count(DISTINCT trial_index) FROM traces WHERE run = ?1 "
      "GROUP BY point, learn_seed, agent ORDER BY point, learn_seed, agent");
  s.BindInt(1, run_);
  std::vector<TrialCount> out;
  while (s.Step()) {
    out.push_back(
        {static_cast<int>(s.IntAt(0)), static_cast<int>(s.IntAt(1)), s.TextAt(2), static_cast<int>(s.IntAt(3))});
  }
  return out;
}

std::vector<TrialRecord> ResultStore::ReadTrials(int point, int learn_seed, const std::string& agent) const {
  VerifyTrials(point, learn_seed, agent);
  const auto& table = tables::Trials();
  auto s = db_->Prepare("SELECT trial_index, " + table.SelectList(*db_) + " FROM trials WHERE " + kAgentKey +
                        " ORDER BY trial_index");
  BindKey(s, run_, point, learn_seed, &agent);
  std::vector<TrialRecord> out;
  while (s.Step() && s.IntAt(0) == static_cast<std::int64_t>(out.size())) table.Read(s, 1, out.emplace_back());
  return out;
}

void ResultStore::WriteDiagnostics(int point, int learn_seed, const std::string& agent, const DiagnosticsRecord& d) {
  sql::Transaction t(*db_);
  RequireAgent(point, learn_seed, agent);
  if (const auto stored = ReadDiagnostics(point, learn_seed, agent)) {
    if (!Same(*stored, d)) {
      throw StoreError(db_->Path() + ": " + Where(point, learn_seed, agent) +
                       ": diagnostics are stored with different content; refusing to overwrite");
    }
    return;
  }
  const auto& table = tables::Diagnostics();
  auto s = db_->Prepare(table.InsertSql({"run", "point", "learn_seed", "agent"}));
  BindKey(s, run_, point, learn_seed, &agent);
  table.Bind(s, 5, d);
  s.Run();
  const auto& latencies = tables::Latencies();
  auto lat = db_->Prepare(latencies.InsertSql({"run", "point", "learn_seed", "agent", "event_index"}));
  for (std::size_t i = 0; i < d.latencies.size(); ++i) {
    BindKey(lat, run_, point, learn_seed, &agent);
    lat.BindInt(5, static_cast<std::int64_t>(i));
    latencies.Bind(lat, 6, d.latencies[i]);
    lat.Run();
  }
  sums::Resum(*db_, run_, "diagnostics", point, learn_seed);
  sums::AddAgentRows(*db_, run_, "latencies", point, learn_seed, agent);  // its rows are new: added, not all rehashed
  t.Commit();
}

std::optional<DiagnosticsRecord> ResultStore::ReadDiagnostics(int point, int learn_seed,
                                                              const std::string& agent) const {
  const auto& table = tables::Diagnostics();
  auto s = db_->Prepare("SELECT " + table.SelectList(*db_) + " FROM diagnostics WHERE " + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  if (!s.Step()) return std::nullopt;
  DiagnosticsRecord d;
  table.Read(s, 0, d);
  const auto& latencies = tables::Latencies();
  auto lat = db_->Prepare("SELECT " + latencies.SelectList(*db_) + " FROM latencies WHERE " + kAgentKey +
                          " ORDER BY event_index");
  BindKey(lat, run_, point, learn_seed, &agent);
  while (lat.Step()) latencies.Read(lat, 0, d.latencies.emplace_back());
  return d;
}

void ResultStore::WriteStop(int point, int learn_seed, const std::string& agent, const records::StopRecord& st) {
  if (!has_stops_)
    throw StoreError(db_->Path() + ": a version-1 store opened to read has no stops table; open it to write (Open)");
  sql::Transaction t(*db_);
  RequireAgent(point, learn_seed, agent);
  if (const auto stored = ReadStop(point, learn_seed, agent)) {
    const bool same = Same(*stored, st);
    if (!same) {
      throw StoreError(db_->Path() + ": " + Where(point, learn_seed, agent) +
                       ": its adaptive stop is stored with different content; refusing to overwrite");
    }
    return;
  }
  const auto& table = tables::Stops();
  auto s = db_->Prepare(table.InsertSql({"run", "point", "learn_seed", "agent"}));
  BindKey(s, run_, point, learn_seed, &agent);
  table.Bind(s, 5, st);
  s.Run();
  sums::Resum(*db_, run_, "stops", point, learn_seed);
  t.Commit();
}

std::optional<records::StopRecord> ResultStore::ReadStop(int point, int learn_seed, const std::string& agent) const {
  if (!has_stops_) return std::nullopt;  // a version-1 store, read as it is: no adaptive units
  const auto& table = tables::Stops();
  auto s = db_->Prepare("SELECT " + table.SelectList(*db_) + " FROM stops WHERE " + kAgentKey);
  BindKey(s, run_, point, learn_seed, &agent);
  if (!s.Step()) return std::nullopt;
  records::StopRecord out;
  table.Read(s, 0, out);
  return out;
}

void ResultStore::WriteModel(int point, int learn_seed, const std::string& key, const std::string& bytes) {
  sql::Transaction t(*db_);
  if (const auto stored = ReadModel(point, learn_seed, key)) {
    if (*stored != bytes) {
      throw StoreError(db_->Path() + ": " + Where(point, learn_seed, "") + ": model '" + key +
                       "' is stored with different bytes; refusing to overwrite");
    }
    return;
  }
  auto s = db_->Prepare("INSERT INTO models VALUES (?1, ?2, ?3, ?4, ?5)");
  BindKey(s, run_, point, learn_seed);
  s.BindText(4, key).BindBlob(5, bytes).Run();
  sums::Resum(*db_, run_, "models", point, learn_seed);
  t.Commit();
}

std::optional<std::string> ResultStore::ReadModel(int point, int learn_seed, const std::string& key) const {
  auto s = db_->Prepare(std::string("SELECT blob FROM models WHERE ") + kKey + " AND key = ?4");
  BindKey(s, run_, point, learn_seed, &key);
  if (!s.Step()) return std::nullopt;
  sums::VerifyScope(*db_, run_, "models", point, learn_seed);  // a blob edited or swapped is never used
  return s.BlobAt(0);
}

void ResultStore::WriteTrace(int point, int learn_seed, const std::string& agent, int trial,
                             const std::vector<records::TraceRow>& rows) {
  sql::Transaction t(*db_);
  RequireAgent(point, learn_seed, agent);
  auto clear = db_->Prepare(std::string("DELETE FROM traces WHERE ") + kAgentKey + " AND trial_index = ?5");
  BindKey(clear, run_, point, learn_seed, &agent);
  clear.BindInt(5, trial).Run();
  const auto& table = tables::Traces();
  auto add = db_->Prepare(table.InsertSql({"run", "point", "learn_seed", "agent", "trial_index"}));
  for (const auto& r : rows) {
    BindKey(add, run_, point, learn_seed, &agent);
    add.BindInt(5, trial);
    table.Bind(add, 6, r);
    add.Run();
  }
  sums::Resum(*db_, run_, "traces", point, learn_seed);
  t.Commit();
}

std::vector<records::TraceRow> ResultStore::ReadTrace(int point, int learn_seed, const std::string& agent,
                                                      int trial) const {
  const auto& table = tables::Traces();
  auto s = db_->Prepare("SELECT " + table.SelectList(*db_) + " FROM traces WHERE " + kAgentKey +
                        " AND trial_index = ?5 ORDER BY step");
  BindKey(s, run_, point, learn_seed, &agent);
  s.BindInt(5, trial);
  std::vector<records::TraceRow> out;
  while (s.Step()) table.Read(s, 0, out.emplace_back());
  return out;
}

}  // namespace mmrl::bench
