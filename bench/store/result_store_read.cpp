// Reading a whole sweep point back as the report's RunRecord, so a report can be drawn from the
// store alone.

#include "bench/store/result_store.h"
#include "bench/store/store_json.h"
#include "bench/store/store_tables.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>

namespace mmrl::bench {

namespace {

// A self-assignment row read back holds one entry per module in each per-module list, indices
// into the run's behaviours and shares in [0, 1]: a row that does not (a store from a build with
// a bug, or from before checksums, edited) is refused rather than reported.
void CheckSelfAssignment(const records::SelfAssignmentRecord& a, int run_behaviours, const std::string& where) {
  const auto fail = [&](const std::string& what) {
    throw StoreError(where + ": " + what + "; the row cannot be reported: rerun its command into a new store");
  };
  const auto n = static_cast<std::size_t>(std::max(a.modules, 0));
  const int behaviours = std::max(a.behaviours, run_behaviours);
  if (a.modules < 1) fail(fmt::format("modules is {}, expected at least 1", a.modules));
  if (a.module_transitions.size() != n || a.majority.size() != n || a.purity.size() != n) {
    fail(fmt::format("{} modules but {} module_transitions, {} majority and {} purity entries", a.modules,
                     a.module_transitions.size(), a.majority.size(), a.purity.size()));
  }
  for (std::size_t m = 0; m < n; ++m) {
    if (a.majority[m] < 0 || (behaviours > 0 && a.majority[m] >= behaviours))
      fail(fmt::format("module {}'s majority behaviour is {}, expected an index below {}", m, a.majority[m],
                       behaviours));
    if (!(a.purity[m] >= 0.0 && a.purity[m] <= 1.0))
      fail(fmt::format("module {}'s purity is {}, expected a share in [0, 1]", m, a.purity[m]));
    if (!(a.module_transitions[m] >= 0.0))
      fail(fmt::format("module {} has {} transitions", m, a.module_transitions[m]));
  }
  if (!(a.purity_overall >= 0.0 && a.purity_overall <= 1.0))
    fail(fmt::format("purity_overall is {}, expected a share in [0, 1]", a.purity_overall));
  if (!(a.ari >= -1.0 && a.ari <= 1.0)) fail(fmt::format("ari is {}, expected a value in [-1, 1]", a.ari));
}

}  // namespace
namespace {

double OrZero(const sql::Statement& s, int col) { return s.NullAt(col) ? 0.0 : s.RealAt(col); }

}  // namespace

records::RunRecord ResultStore::ReadPoint(int point) const {
  records::RunRecord r;
  r.name = identity_.name;
  r.config_path = identity_.config_path;
  r.config_dump = identity_.config_dump;
  r.revision = identity_.revision;
  r.config_hash = identity_.config_hash;
  r.seed = identity_.base_seed;

  auto setup = db_->Prepare(
      "SELECT threads, field_width, field_length, control_period, behaviours, modules, module_of_behaviour, "
      "figure_agent, figure_trial, explore_seconds, plan_seconds, eval_seconds, total_seconds, behaviours IS NULL "
      "FROM points WHERE run = ?1 AND point_index = ?2");
  setup.BindInt(1, run_).BindInt(2, point);
  if (!setup.Step()) throw std::invalid_argument("ReadPoint: point " + std::to_string(point) + " is not in the store");
  if (setup.IntAt(13) == 0) {  // WritePointSetup ran
    r.threads = static_cast<int>(setup.IntAt(0));
    r.field_width = OrZero(setup, 1);
    r.field_length = OrZero(setup, 2);
    r.control_period = OrZero(setup, 3);
    r.behaviours = json::ParseStrings(setup.TextAt(4));
    r.modules = json::ParseStrings(setup.TextAt(5));
    r.module_of_behaviour = json::ParseInts(setup.TextAt(6));
    r.figure_agent = setup.TextAt(7);
    r.figure_trial = static_cast<int>(setup.IntAt(8));
    r.explore_seconds = OrZero(setup, 9);
    r.plan_seconds = OrZero(setup, 10);
    r.eval_seconds = OrZero(setup, 11);
    r.total_seconds = OrZero(setup, 12);
  }
  const auto& contrast_table = tables::Contrasts();
  auto contrasts = db_->Prepare("SELECT " + contrast_table.SelectList(*db_) +
                                " FROM contrasts WHERE run = ?1 AND point = ?2 ORDER BY contrast_index");
  contrasts.BindInt(1, run_).BindInt(2, point);
  while (contrasts.Step()) contrast_table.Read(contrasts, 0, r.contrasts.emplace_back());

  // Learn seeds: those recorded, and those with only agents so far.
  auto seeds = db_->Prepare(
      "SELECT learn_seed FROM learn_seeds WHERE run = ?1 AND point = ?2 UNION "
      "SELECT learn_seed FROM agents WHERE run = ?1 AND point = ?2 ORDER BY learn_seed");
  seeds.BindInt(1, run_).BindInt(2, point);
  std::vector<int> indices;
  while (seeds.Step()) indices.push_back(static_cast<int>(seeds.IntAt(0)));
  for (const int index : indices) {
    records::LearnSeedRecord ls;
    ls.index = index;
    const auto& seed_table = tables::LearnSeeds();
    auto info = db_->Prepare("SELECT " + seed_table.SelectList(*db_) +
                             " FROM learn_seeds WHERE run = ?1 AND point = ?2 AND learn_seed = ?3");
    info.BindInt(1, run_).BindInt(2, point).BindInt(3, index);
    if (info.Step()) seed_table.Read(info, 0, ls);
    if (has_self_) {
      const auto& table = tables::SelfAssignments();
      auto self = db_->Prepare("SELECT " + table.SelectList(*db_) +
                               " FROM self_assignments WHERE run = ?1 AND point = ?2 AND learn_seed = ?3");
      self.BindInt(1, run_).BindInt(2, point).BindInt(3, index);
      if (self.Step()) {
        table.Read(self, 0, ls.self_assignment.emplace());
        CheckSelfAssignment(
            *ls.self_assignment, static_cast<int>(r.behaviours.size()),
            fmt::format("{}: table self_assignments, point {}, learning seed {}", db_->Path(), point, index));
      }
    }
    const auto& plan_table = tables::Plans();
    auto plans = db_->Prepare("SELECT " + plan_table.SelectList(*db_) +
                              " FROM plans WHERE run = ?1 AND point = ?2 AND learn_seed = ?3 ORDER BY module_index");
    plans.BindInt(1, run_).BindInt(2, point).BindInt(3, index);
    while (plans.Step()) plan_table.Read(plans, 0, ls.plans.emplace_back());
    const auto& agent_table = tables::Agents();
    auto agents = db_->Prepare("SELECT " + agent_table.SelectList(*db_) +
                               " FROM agents WHERE run = ?1 AND point = ?2 AND learn_seed = ?3 ORDER BY agent_index");
    agents.BindInt(1, run_).BindInt(2, point).BindInt(3, index);
    while (agents.Step()) {
      records::AgentRecord& a = ls.agents.emplace_back();
      agent_table.Read(agents, 0, a);
      a.trials = ReadTrials(point, index, a.name);
      a.diagnostics = ReadDiagnostics(point, index, a.name);
      a.stop = ReadStop(point, index, a.name);
    }
    if (r.figure.empty() && !r.figure_agent.empty() && r.figure_trial >= 0) {
      r.figure = ReadTrace(point, index, r.figure_agent, r.figure_trial);
    }
    r.learn_seeds.push_back(std::move(ls));
  }
  return r;
}

bool ResultStore::LearnSeedStored(int point, int learn_seed) const {
  auto s = db_->Prepare(
      "SELECT (SELECT count(*) FROM learn_seeds WHERE run = ?1 AND point = ?2 AND learn_seed = ?3) > 0 AND "
      "(SELECT count(*) FROM plans WHERE run = ?1 AND point = ?2 AND learn_seed = ?3) > 0");
  s.BindInt(1, run_).BindInt(2, point).BindInt(3, learn_seed);
  return s.Step() && s.IntAt(0) != 0;
}

}  // namespace mmrl::bench
