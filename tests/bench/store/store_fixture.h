// The results store tests' fixture and sample records (result_store_test.cpp, result_store_integrity_test.cpp).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include "bench/store/result_store.h"

namespace mmrl::bench::store_test {

namespace fs = std::filesystem;
using records::AgentRecord;
using records::DiagnosticsRecord;
using records::LearnSeedRecord;
using records::RunRecord;
using records::TrialRecord;

// A fresh folder per test, removed afterwards.
class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mmrl_store_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name = "results.db") const { return (dir_ / name).string(); }
  fs::path dir_;
};

inline RunIdentity Identity() {
  return {"paper",
          "configs/paper.yaml",
          "gate.lambda: 20\ngate.window: 30\nseed: 7\ntrials: 1000\n",
          0xfedcba9876543210ull,
          "gate.lambda=10,20",
          "v1.2-3-gabc",
          0x9e3779b97f4a7c15ull};
}

inline AgentRecord Named(const std::string& name) {
  AgentRecord a;
  a.name = name;
  return a;
}

inline TrialRecord Trial(int i) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {0xffffffff00000000ull + static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ull,
          i % 3 == 0   ? "caught"
          : i % 3 == 1 ? "timeout"
                       : "invalid",
          i % 3 == 0,
          100 + i,
          i % 5 == 0,
          i % 3 == 2 ? nan : 0.1 * i + 1.0 / 3.0,
          2.0 / (i + 1)};
}

inline std::vector<TrialRecord> Trials(int first, int n) {
  std::vector<TrialRecord> out;
  for (int i = first; i < first + n; ++i) out.push_back(Trial(i));
  return out;
}

// A run record with every field filled, as a run would leave it for one point.
inline RunRecord Sample() {
  const RunIdentity id = Identity();
  RunRecord r;
  r.name = id.name;
  r.config_path = id.config_path;
  r.config_dump = id.config_dump;
  r.revision = id.revision;
  r.config_hash = id.config_hash;
  r.seed = id.base_seed;
  r.threads = 2;
  r.field_width = 3.5;
  r.field_length = 4.25;
  r.control_period = 0.033;
  r.behaviours = {"chase", "block", "a \"quoted\"\\name"};
  r.modules = {"m_chase", "m_block"};
  r.module_of_behaviour = {0, 1, 1};
  r.contrasts = {{"multi", "single", "does gating help?"}, {"best:gate", "oracle", "how far from the oracle?"}};
  r.figure_agent = "multi";
  r.figure_trial = 3;
  r.figure = {{0, 0.1, 0.2, 0.3, 1.0, 1.1, 2.0, 2.1, 0, 1, {0.25, 0.75}},
              {1, 0.11, 0.21, 0.31, 1.0, 1.1, 2.0, 2.1, 1, -1, {}}};
  r.explore_seconds = 1.5;
  r.plan_seconds = 2.5;
  r.eval_seconds = 3.5;
  r.total_seconds = 7.75;
  for (int s = 0; s < 2; ++s) {
    LearnSeedRecord ls;
    ls.index = s;
    ls.explored_transitions = 0x8000000000000001ull + static_cast<std::uint64_t>(s);
    ls.heldout_transitions = 12345;
    ls.plans = {{"m_chase", "factored", "value-iteration", 40, 41, true, 1e-9, 2e-8, 42000000, 0.125, 1156},
                {"m_block", "explicit", "policy-iteration", 3, 90, false, std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::quiet_NaN(), 7, 0.5}};
    ls.cross_logloss = {{0.1, 1.0 / 3.0}, {std::numeric_limits<double>::infinity(), -0.0}};
    if (s == 1) {  // one seed self-assigned, the other not: absent stays absent
      records::SelfAssignmentRecord a;
      a.modules = 2, a.behaviours = 3, a.transitions = 5000000000ull, a.module_transitions = {3e9, 2e9};
      a.majority = {2, 0}, a.purity = {0.75, 1.0 / 3.0}, a.purity_overall = 0.6, a.ari = -0.01;
      a.score_by_modules = {-1e6, -9.9e5, -9.95e5}, a.truth_gain = -42.5, a.truth_evidence_gain = 7.25,
      a.proposals = 12, a.iterations = 77, a.seconds = 0.125;
      ls.self_assignment = a;
    }
    ls.explore_seconds = 0.25;
    ls.plan_seconds = 0.5;
    ls.eval_seconds = 0.75;
    AgentRecord multi;
    multi.name = "multi";
    multi.description = "modules gated by likelihood";
    multi.group = "gate";
    multi.gated = true;
    multi.paper = records::PublishedRate{412, 500};
    multi.trials = Trials(0, 10);
    multi.seconds = 9.5;
    DiagnosticsRecord d;
    d.steps = 1000;
    d.correct = 800;
    d.confusion = {{500, 20}, {180, 300}, {}};
    d.latencies = {{12, false}, {300, true}};
    d.entropy_sum = 123.456789012345678;
    d.entropy_steps = 990;
    d.disagree = 77;
    d.costly = 5;
    multi.diagnostics = d;
    if (s == 1) multi.stop = records::StopRecord{"random", 0.05, 5, 10, 1.0 / 3.0 * 1e3, 9, 1, true};
    AgentRecord random;
    random.name = "random";
    random.trials = Trials(100, 4);
    ls.agents = {multi, random};
    r.learn_seeds.push_back(ls);
  }
  return r;
}

// Every field of a record as text, doubles in hex so that equal text is equal bits.
inline std::string Text(const RunRecord& r) {
  std::ostringstream o;
  o << std::hexfloat;
  o << r.name << '|' << r.config_path << '|' << r.config_dump << '|' << r.revision << '|' << r.config_hash << '|'
    << r.seed << '|' << r.threads << '|' << r.field_width << '|' << r.field_length << '|' << r.control_period << '\n';
  for (const auto& b : r.behaviours) o << "behaviour " << b << '\n';
  for (const auto& m : r.modules) o << "module " << m << '\n';
  for (const int m : r.module_of_behaviour) o << "map " << m << '\n';
  for (const auto& c : r.contrasts) o << "contrast " << c.a << '|' << c.b << '|' << c.question << '\n';
  o << "figure " << r.figure_agent << ' ' << r.figure_trial << '\n';
  for (const auto& t : r.figure) {
    o << t.step << ' ' << t.robot_x << ' ' << t.robot_y << ' ' << t.robot_theta << ' ' << t.ball_x << ' ' << t.ball_y
      << ' ' << t.opp_x << ' ' << t.opp_y << ' ' << t.behaviour << ' ' << t.module;
    for (const double g : t.gates) o << ' ' << g;
    o << '\n';
  }
  o << r.explore_seconds << ' ' << r.plan_seconds << ' ' << r.eval_seconds << ' ' << r.total_seconds << '\n';
  for (const auto& ls : r.learn_seeds) {
    o << "seed " << ls.index << ' ' << ls.explored_transitions << ' ' << ls.heldout_transitions << ' '
      << ls.explore_seconds << ' ' << ls.plan_seconds << ' ' << ls.eval_seconds << '\n';
    if (const auto& a = ls.self_assignment) {
      o << "self " << a->modules << ' ' << a->behaviours << ' ' << a->transitions << ' ' << a->purity_overall << ' '
        << a->ari << ' ' << a->proposals << ' ' << a->iterations << ' ' << a->truth_gain << ' '
        << a->truth_evidence_gain << ' ' << a->seconds;
      for (const auto* v : {&a->module_transitions, &a->purity, &a->score_by_modules}) {
        for (const double x : *v) o << ' ' << x;
        o << " |";
      }
      for (const int m : a->majority) o << ' ' << m;
      o << '\n';
    }
    for (const auto& row : ls.cross_logloss) {
      o << "logloss";
      for (const double x : row) o << ' ' << x;
      o << '\n';
    }
    for (const auto& p : ls.plans) {
      o << "plan " << p.name << ' ' << p.form << ' ' << p.method << ' ' << p.iterations << ' ' << p.sweeps << ' '
        << p.converged << ' ' << p.residual << ' ' << p.error_bound << ' ' << p.nonzeros << ' ' << p.seconds << ' '
          << p.states << '\n';
    }
    for (const auto& a : ls.agents) {
      o << "agent " << a.name << '|' << a.description << '|' << a.group << '|' << a.gated << '|' << a.seconds << '|'
        << (a.paper ? std::to_string(a.paper->successes) + "/" + std::to_string(a.paper->trials) : "-") << '\n';
      for (const auto& t : a.trials) {
        o << "trial " << t.seed << ' ' << t.outcome << ' ' << t.success << ' ' << t.steps << ' ' << t.collided << ' '
          << t.final_ball_distance << ' ' << t.final_opponent_distance << '\n';
      }
      if (const auto& d = a.diagnostics) {
        o << "diag " << d->steps << ' ' << d->correct << ' ' << d->entropy_sum << ' ' << d->entropy_steps << ' '
          << d->disagree << ' ' << d->costly << '\n';
        for (const auto& row : d->confusion) {
          o << "confusion";
          for (const long x : row) o << ' ' << x;
          o << '\n';
        }
        for (const auto& l : d->latencies) o << "latency " << l.time << ' ' << l.censored << '\n';
      }
      if (const auto& st = a.stop) {
        o << "stop " << st->baseline << ' ' << st->alpha << ' ' << st->block << ' ' << st->trials << ' ' << st->e_value
          << ' ' << st->agent_wins << ' ' << st->baseline_wins << ' ' << st->decided << '\n';
      }
    }
  }
  return o.str();
}

// Writes a run record's point 0 through the store's API, as a runner would.
inline void Write(ResultStore& store, const RunRecord& r) {
  store.WritePoint({0, "lambda=20", {"gate.lambda=20"}});
  store.WritePointSetup(0, r);
  for (const auto& ls : r.learn_seeds) {
    store.WriteLearnSeed(0, ls);
    store.WritePlans(0, ls.index, ls.plans);
    for (std::size_t i = 0; i < ls.agents.size(); ++i) {
      const auto& a = ls.agents[i];
      store.WriteAgent(0, ls.index, static_cast<int>(i), a);
      if (a.stop) store.WriteStop(0, ls.index, a.name, *a.stop);
      store.WriteTrials(0, ls.index, a.name, 0, a.trials);
      if (a.diagnostics) store.WriteDiagnostics(0, ls.index, a.name, *a.diagnostics);
    }
  }
  store.WriteTrace(0, 0, r.figure_agent, r.figure_trial, r.figure);
}

inline std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

}  // namespace mmrl::bench::store_test
