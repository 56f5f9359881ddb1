#include "bench/store/result_store.h"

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

namespace mmrl::bench {
namespace {

namespace fs = std::filesystem;
using reports::AgentRecord;
using reports::DiagnosticsRecord;
using reports::LearnSeedRecord;
using reports::RunRecord;
using reports::TrialRecord;

// A fresh folder per test, removed afterwards.
class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mmrl_store_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name = "results.db") const { return (dir_ / name).string(); }
  fs::path dir_;
};

RunIdentity Identity() {
  return {"paper", "configs/paper.yaml", "gate.lambda: 20\ngate.window: 30\nseed: 7\ntrials: 1000\n",
          0xfedcba9876543210ull, "gate.lambda=10,20", "v1.2-3-gabc", 0x9e3779b97f4a7c15ull};
}

AgentRecord Named(const std::string& name) {
  AgentRecord a;
  a.name = name;
  return a;
}

TrialRecord Trial(int i) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {0xffffffff00000000ull + static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ull,
          i % 3 == 0 ? "caught" : i % 3 == 1 ? "timeout" : "invalid", i % 3 == 0, 100 + i, i % 5 == 0,
          i % 3 == 2 ? nan : 0.1 * i + 1.0 / 3.0, 2.0 / (i + 1)};
}

std::vector<TrialRecord> Trials(int first, int n) {
  std::vector<TrialRecord> out;
  for (int i = first; i < first + n; ++i) out.push_back(Trial(i));
  return out;
}

// A run record with every field filled, as a run would leave it for one point.
RunRecord Sample() {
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
  r.figure = {{0, 0.1, 0.2, 0.3, 1.0, 1.1, 2.0, 2.1, 0, 1, {0.25, 0.75}}, {1, 0.11, 0.21, 0.31, 1.0, 1.1, 2.0, 2.1, 1, -1, {}}};
  r.explore_seconds = 1.5;
  r.plan_seconds = 2.5;
  r.eval_seconds = 3.5;
  r.total_seconds = 7.75;
  for (int s = 0; s < 2; ++s) {
    LearnSeedRecord ls;
    ls.index = s;
    ls.explored_transitions = 0x8000000000000001ull + static_cast<std::uint64_t>(s);
    ls.heldout_transitions = 12345;
    ls.plans = {{"m_chase", "factored", "value-iteration", 40, 41, true, 1e-9, 2e-8, 42000000, 0.125},
                {"m_block", "explicit", "policy-iteration", 3, 90, false, std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::quiet_NaN(), 7, 0.5}};
    ls.cross_logloss = {{0.1, 1.0 / 3.0}, {std::numeric_limits<double>::infinity(), -0.0}};
    if (s == 1) {  // one seed self-assigned, the other not: absent stays absent
      reports::SelfAssignmentRecord a;
      a.modules = 2, a.behaviours = 3, a.transitions = 5000000000ull, a.module_transitions = {3e9, 2e9};
      a.majority = {2, 0}, a.purity = {0.75, 1.0 / 3.0}, a.purity_overall = 0.6, a.ari = -0.01;
      a.score_by_modules = {-1e6, -9.9e5, -9.95e5}, a.truth_gain = -42.5, a.truth_evidence_gain = 7.25, a.proposals = 12, a.iterations = 77, a.seconds = 0.125;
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
    multi.paper = reports::PublishedRate{412, 500};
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
    if (s == 1) multi.stop = reports::StopRecord{"random", 0.05, 5, 10, 1.0 / 3.0 * 1e3, 9, 1, true};
    AgentRecord random;
    random.name = "random";
    random.trials = Trials(100, 4);
    ls.agents = {multi, random};
    r.learn_seeds.push_back(ls);
  }
  return r;
}

// Every field of a record as text, doubles in hex so that equal text is equal bits.
std::string Text(const RunRecord& r) {
  std::ostringstream o;
  o << std::hexfloat;
  o << r.name << '|' << r.config_path << '|' << r.config_dump << '|' << r.revision << '|' << r.config_hash << '|' << r.seed
    << '|' << r.threads << '|' << r.field_width << '|' << r.field_length << '|' << r.control_period << '\n';
  for (const auto& b : r.behaviours) o << "behaviour " << b << '\n';
  for (const auto& m : r.modules) o << "module " << m << '\n';
  for (const int m : r.module_of_behaviour) o << "map " << m << '\n';
  for (const auto& c : r.contrasts) o << "contrast " << c.a << '|' << c.b << '|' << c.question << '\n';
  o << "figure " << r.figure_agent << ' ' << r.figure_trial << '\n';
  for (const auto& t : r.figure) {
    o << t.step << ' ' << t.robot_x << ' ' << t.robot_y << ' ' << t.robot_theta << ' ' << t.ball_x << ' ' << t.ball_y << ' '
      << t.opp_x << ' ' << t.opp_y << ' ' << t.behaviour << ' ' << t.module;
    for (const double g : t.gates) o << ' ' << g;
    o << '\n';
  }
  o << r.explore_seconds << ' ' << r.plan_seconds << ' ' << r.eval_seconds << ' ' << r.total_seconds << '\n';
  for (const auto& ls : r.learn_seeds) {
    o << "seed " << ls.index << ' ' << ls.explored_transitions << ' ' << ls.heldout_transitions << ' ' << ls.explore_seconds
      << ' ' << ls.plan_seconds << ' ' << ls.eval_seconds << '\n';
    if (const auto& a = ls.self_assignment) {
      o << "self " << a->modules << ' ' << a->behaviours << ' ' << a->transitions << ' ' << a->purity_overall << ' ' << a->ari
        << ' ' << a->proposals << ' ' << a->iterations << ' ' << a->truth_gain << ' ' << a->truth_evidence_gain << ' ' << a->seconds;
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
        << p.converged << ' ' << p.residual << ' ' << p.error_bound << ' ' << p.nonzeros << ' ' << p.seconds << '\n';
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
        o << "stop " << st->baseline << ' ' << st->alpha << ' ' << st->block << ' ' << st->trials << ' ' << st->e_value << ' '
          << st->agent_wins << ' ' << st->baseline_wins << ' ' << st->decided << '\n';
      }
    }
  }
  return o.str();
}

// Writes a run record's point 0 through the store's API, as a runner would.
void Write(ResultStore& store, const RunRecord& r) {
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

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST_F(StoreTest, RoundTripsEveryRecordType) {
  const RunRecord sample = Sample();
  auto store = ResultStore::Open(Path(), Identity());
  EXPECT_FALSE(store.Resumed());
  Write(store, sample);
  EXPECT_EQ(Text(store.ReadPoint(0)), Text(sample));
  ASSERT_EQ(store.Points().size(), 1u);
  EXPECT_EQ(store.Points()[0].id, "lambda=20");
  EXPECT_EQ(store.Points()[0].overrides, std::vector<std::string>{"gate.lambda=20"});
  const std::string blob("\0\1\2model\xff", 9);
  store.WriteModel(0, 1, "forward/ball", blob);
  store.WriteModel(0, 1, "empty", "");
  EXPECT_EQ(store.ReadModel(0, 1, "forward/ball"), blob);
  EXPECT_EQ(store.ReadModel(0, 1, "empty"), std::string());
  EXPECT_FALSE(store.ReadModel(0, 0, "forward/ball").has_value());
  EXPECT_EQ(store.ReadTrace(0, 0, "multi", 3).size(), 2u);
  EXPECT_TRUE(store.ReadTrace(0, 1, "multi", 3).empty());
}

TEST_F(StoreTest, ResumeReturnsExactlyWhatWasWritten) {
  const RunRecord sample = Sample();
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, sample);
    store.WriteModel(0, 0, "model", "bytes");
    store.WriteTrials(0, 1, "random", 4, Trials(104, 3));
  }
  auto store = ResultStore::Open(Path(), Identity());
  EXPECT_TRUE(store.Resumed());
  RunRecord expected = sample;
  for (const auto& t : Trials(104, 3)) expected.learn_seeds[1].agents[1].trials.push_back(t);
  EXPECT_EQ(Text(store.ReadPoint(0)), Text(expected));
  EXPECT_EQ(store.TrialsDone(0, 0, "multi"), 10);
  EXPECT_EQ(store.TrialsDone(0, 1, "random"), 7);
  EXPECT_EQ(store.TrialsDone(0, 1, "nobody"), 0);
  const auto counts = store.TrialCounts();
  ASSERT_EQ(counts.size(), 4u);
  EXPECT_EQ(counts[3].agent, "random");
  EXPECT_EQ(counts[3].done, 7);
  EXPECT_EQ(store.ReadModel(0, 0, "model"), "bytes");
  // Writing the same again, as a deterministic resumed run would, changes nothing.
  Write(store, sample);
  EXPECT_EQ(Text(store.ReadPoint(0)), Text(expected));
  // A reader needs no identity.
  auto reader = ResultStore::OpenExisting(Path());
  EXPECT_EQ(Text(reader.ReadPoint(0)), Text(expected));
  EXPECT_EQ(ResultStore::RunNames(Path()), std::vector<std::string>{"paper"});
}

// Schema version 2 added the stops table. A version-1 store is read as it is (no stops) without
// a byte changing, a run refused on it leaves it untouched, and the run accepted to write upgrades
// it in place keeping every row; a stop is written once; a newer version is refused.
TEST_F(StoreTest, VersionOneStoresAreReadAsTheyAreAndUpgradedOnlyToWrite) {
  RunRecord sample = Sample();
  for (auto& ls : sample.learn_seeds) {
    ls.agents[0].stop.reset();
    ls.self_assignment.reset();  // version 1 had neither
  }
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, sample);
  }
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("DROP TABLE stops; DROP TABLE trial_sums; DROP TABLE self_assignments; UPDATE meta SET value = '1' WHERE key = 'schema_version';");
  }
  const auto version = [&] {
    sql::Database db(Path(), sql::Database::Mode::kReadOnly);
    auto v = db.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
    v.Step();
    return v.TextAt(0);
  };
  // Checkpointed, so the bytes of the file are all of the store.
  { sql::Database db(Path(), sql::Database::Mode::kReadWrite); db.Exec("PRAGMA wal_checkpoint(TRUNCATE);"); }
  const std::string before = Bytes(Path());
  {
    auto reader = ResultStore::OpenExisting(Path());
    EXPECT_EQ(Text(reader.ReadPoint(0)), Text(sample)) << "read as it was";
    EXPECT_FALSE(reader.ReadStop(0, 1, "multi").has_value());
    EXPECT_NE(ErrorOf([&] { reader.WriteStop(0, 1, "multi", {}); }).find("opened to read"), std::string::npos);
  }
  RunIdentity other = Identity();
  other.config_dump += "model.prior: 2\n";
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), other); }).find("cannot resume"), std::string::npos);
  { sql::Database db(Path(), sql::Database::Mode::kReadWrite); db.Exec("PRAGMA wal_checkpoint(TRUNCATE);"); }
  EXPECT_EQ(version(), "1") << "neither reading nor a refused run upgrades it";
  EXPECT_EQ(Bytes(Path()), before) << "left untouched";
  {
    ResultStore::Open(Path(), RunIdentity{"another", "", "x: 1\n", 1, "", "r", 1});
    EXPECT_EQ(version(), "5") << "a new run accepted into it upgrades it too";
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("DROP TABLE stops; DROP TABLE trial_sums; DROP TABLE self_assignments; UPDATE meta SET value = '1' WHERE key = 'schema_version';");
  }
  {
    auto store = ResultStore::Open(Path(), Identity());
    EXPECT_EQ(version(), "5");
    EXPECT_EQ(Text(store.ReadPoint(0)), Text(sample)) << "every row kept";
    const reports::StopRecord stop{"random", 0.05, 5, 10, 42.0, 9, 1, true};
    store.WriteStop(0, 1, "multi", stop);
    store.WriteStop(0, 1, "multi", stop);  // the same again: a no-op
    reports::StopRecord changed = stop;
    changed.trials = 5;
    EXPECT_NE(ErrorOf([&] { store.WriteStop(0, 1, "multi", changed); }).find("adaptive stop is stored with different content"),
              std::string::npos);
    EXPECT_EQ(store.ReadStop(0, 1, "multi")->trials, 10);
    reports::LearnSeedRecord self_seed;  // the upgrade made the self_assignments table too
    self_seed.index = 7;
    self_seed.self_assignment = reports::SelfAssignmentRecord{};
    self_seed.self_assignment->modules = 2;
    store.WriteLearnSeed(0, self_seed);
    const RunRecord back = store.ReadPoint(0);
    ASSERT_EQ(back.learn_seeds.back().index, 7);
    ASSERT_TRUE(back.learn_seeds.back().self_assignment);
    EXPECT_EQ(back.learn_seeds.back().self_assignment->modules, 2);
    EXPECT_FALSE(store.ReadStop(0, 0, "multi").has_value());
  }
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("UPDATE meta SET value = '6' WHERE key = 'schema_version';");
  }
  EXPECT_NE(ErrorOf([&] { ResultStore::OpenExisting(Path()); }).find("schema version '6', this binary reads versions 1 to 5"),
            std::string::npos);
}

// Every unit's trial rows carry a checksum written with them: a row edited (an outcome of
// "banana"), deleted or added behind the store's back is refused when read, naming the unit.
TEST_F(StoreTest, TrialRowsChangedBehindTheStoresBackAreRefusedNamingTheUnit) {
  const RunRecord sample = Sample();
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, sample);
  }
  auto tamper = [&](const std::string& sql_text) {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec(sql_text);
  };
  auto refusal = [&] { return ErrorOf([&] { ResultStore::OpenExisting(Path()).ReadPoint(0); }); };
  ASSERT_EQ(refusal(), "");
  const std::string unit = "point 0, learn seed 1, agent 'multi': its ";
  tamper("UPDATE trials SET outcome = 'banana' WHERE learn_seed = 1 AND agent = 'multi' AND trial_index = 0");
  EXPECT_NE(refusal().find(unit), std::string::npos) << refusal();
  EXPECT_NE(refusal().find("do not match the checksum written with them"), std::string::npos) << refusal();
  tamper("UPDATE trials SET outcome = '" + sample.learn_seeds[1].agents[0].trials[0].outcome +
         "' WHERE learn_seed = 1 AND agent = 'multi' AND trial_index = 0");
  EXPECT_EQ(refusal(), "") << "put back as it was";
  tamper("UPDATE trials SET final_ball_distance = final_ball_distance + 1e-9 WHERE learn_seed = 1 AND agent = 'multi'");
  EXPECT_NE(refusal().find(unit), std::string::npos) << "a measure nudged";
  tamper("DELETE FROM trials WHERE learn_seed = 1 AND agent = 'multi' AND trial_index = 9");
  EXPECT_NE(refusal().find(unit + "9 trial rows"), std::string::npos) << refusal();
  {
    // Writing the deleted row again does not make the unit whole: the checksum vouches only for
    // rows written with it, so a store changed behind its back stays refused (use a fresh one).
    auto store = ResultStore::Open(Path(), Identity());
    const auto& trials = sample.learn_seeds[1].agents[0].trials;
    store.WriteTrials(0, 1, "multi", 9, std::span(trials).subspan(9));
    EXPECT_NE(ErrorOf([&] { store.ReadPoint(0); }).find(unit + "10 trial rows"), std::string::npos);
  }
  tamper("INSERT INTO trials SELECT run, point, learn_seed, agent, 50, seed, outcome, success, steps, collided, "
         "final_ball_distance, final_opponent_distance FROM trials WHERE learn_seed = 0 AND agent = 'multi' AND trial_index = 0");
  EXPECT_NE(refusal().find("point 0, learn seed 0, agent 'multi': its 11 trial rows"), std::string::npos) << "a row added: " << refusal();
  tamper("DELETE FROM trials WHERE trial_index = 50");
  tamper("UPDATE trial_sums SET checksum = 'zz' WHERE learn_seed = 0 AND agent = 'random'");
  EXPECT_NE(refusal().find("trial checksum: 'zz' is not 16 hex digits"), std::string::npos) << refusal();
  tamper("DELETE FROM trial_sums WHERE learn_seed = 0");
  EXPECT_NE(refusal().find("point 0, learn seed 0, agent"), std::string::npos) << refusal();
  EXPECT_NE(refusal().find("none stored"), std::string::npos) << refusal();
}

// Reading never changes the file, even one kept in rollback mode (opening to write would switch
// it to WAL); rows merged from a store written before checksums get theirs when merged.
TEST_F(StoreTest, ReadingLeavesTheFileAsItIsAndOlderRowsAreSummedWhenMerged) {
  const RunRecord sample = Sample();
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, sample);
  }
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE;");
  }
  const std::string before = Bytes(Path());
  EXPECT_EQ(Text(ResultStore::OpenExisting(Path()).ReadPoint(0)), Text(sample));
  EXPECT_EQ(Bytes(Path()), before) << "reading changed the file";
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);  // as a version-3 store has it
    db.Exec("DROP TABLE trial_sums; UPDATE meta SET value = '3' WHERE key = 'schema_version';");
  }
  auto merged = ResultStore::Open(Path("merged.db"), Identity());
  merged.CopyRunFrom(Path(), 1);
  EXPECT_EQ(Text(merged.ReadPoint(0)), Text(sample)) << "the merged rows verify";
}

// A setting added to mmrl after a run was stored, requested at its default (which keeps the old
// behaviour), does not keep the run from resuming; at another value it does.
TEST_F(StoreTest, SettingsAddedSinceAtTheirDefaultDoNotBlockResume) {
  { auto store = ResultStore::Open(Path(), Identity()); }
  RunIdentity newer = Identity();
  newer.config_dump += "zeta.enabled: false\n";
  newer.config_hash ^= 1;
  StoreOptions options;
  options.default_dump = "gate.lambda: 20\nzeta.enabled: false\n";
  EXPECT_TRUE(ResultStore::Open(Path(), newer, options).Resumed());
  newer.config_dump = Identity().config_dump + "zeta.enabled: true\n";
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), newer, options); }).find("zeta.enabled: (absent) -> true"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), newer); }).find("zeta.enabled: (absent) -> true"), std::string::npos)
      << "without defaults every absent key counts";
  // A dump the key-by-key comparison sees as equal (lines in another order) but whose hash differs
  // is still refused, new defaults or not.
  RunIdentity reordered = Identity();
  reordered.config_dump = "seed: 7\ngate.lambda: 20\ngate.window: 30\ntrials: 1000\nzeta.enabled: false\n";
  reordered.config_hash ^= 2;
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), reordered, options); }).find("config hash"), std::string::npos);
}

TEST_F(StoreTest, TrialsDoneCountsOnlyTheContiguousPrefix) {
  auto store = ResultStore::Open(Path(), Identity());
  store.WritePoint({0, "base", {}});
  store.WriteAgent(0, 0, 0, Named("multi"));
  store.WriteTrials(0, 0, "multi", 0, Trials(0, 5));
  store.WriteTrials(0, 0, "multi", 8, Trials(8, 2));
  EXPECT_EQ(store.TrialsDone(0, 0, "multi"), 5);
  EXPECT_EQ(store.ReadTrials(0, 0, "multi").size(), 5u);
  store.WriteTrials(0, 0, "multi", 5, Trials(5, 3));
  EXPECT_EQ(store.TrialsDone(0, 0, "multi"), 10);
  EXPECT_THROW(store.WriteTrials(0, 0, "unregistered", 0, Trials(0, 1)), std::invalid_argument);
}

TEST_F(StoreTest, ChangedConfigIsRefusedNamingTheKeys) {
  { ResultStore::Open(Path(), Identity()); }
  RunIdentity changed = Identity();
  changed.config_dump = "gate.lambda: 30\ngate.window: 30\nseed: 7\ntrials: 1000\nnew.key: 1\n";
  changed.config_hash = 1;
  const std::string message = ErrorOf([&] { ResultStore::Open(Path(), changed); });
  EXPECT_NE(message.find("gate.lambda: 20 -> 30"), std::string::npos) << message;
  EXPECT_NE(message.find("new.key: (absent) -> 1"), std::string::npos) << message;
  EXPECT_EQ(message.find("gate.window"), std::string::npos) << message;
  EXPECT_EQ(message.find("config hash"), std::string::npos) << "the key diff says it all: " << message;

  RunIdentity seed = Identity();
  seed.base_seed = 8;
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), seed); }).find("base seed"), std::string::npos);
  RunIdentity sweep = Identity();
  sweep.sweep_text = "gate.lambda=10,20,30";
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), sweep); }).find("sweep"), std::string::npos);
  RunIdentity moved = Identity();
  moved.config_path = "/elsewhere/paper.yaml";
  EXPECT_EQ(ErrorOf([&] { ResultStore::Open(Path(), moved); }), "") << "a moved config file is the same config";

  RunIdentity rebuilt = Identity();
  rebuilt.revision = "v1.3";
  const std::string revision = ErrorOf([&] { ResultStore::Open(Path(), rebuilt); });
  EXPECT_NE(revision.find("revision v1.2-3-gabc -> v1.3"), std::string::npos) << revision;
  auto allowed = ResultStore::Open(Path(), rebuilt, {.allow_revision_change = true});
  EXPECT_TRUE(allowed.Resumed());
  EXPECT_EQ(allowed.Identity().revision, "v1.2-3-gabc");

  // Another run name is another run in the same store.
  RunIdentity other = changed;
  other.name = "smoke";
  EXPECT_FALSE(ResultStore::Open(Path(), other).Resumed());
  EXPECT_NE(ErrorOf([&] { ResultStore::OpenExisting(Path()); }).find("several runs"), std::string::npos);
}

TEST_F(StoreTest, ForeignAndDamagedFilesAreRefusedAndLeftUntouched) {
  const auto refused = [&](const std::string& path, const std::string& why) {
    const std::string before = Bytes(path);
    const std::string message = ErrorOf([&] { ResultStore::Open(path, Identity()); });
    EXPECT_NE(message.find(why), std::string::npos) << path << ": " << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_EQ(Bytes(path), before) << path << " was modified";
    EXPECT_FALSE(fs::exists(path + "-wal")) << path;
  };
  {
    std::ofstream(Path("notes.txt")) << "gate.lambda: 20\nthese are my notes, not a database\n";
    refused(Path("notes.txt"), "not an SQLite database");
    // A 0-byte file (a creation stopped before SQLite's first write) is made a store: nothing to lose.
    std::ofstream(Path("empty.db"));
    EXPECT_FALSE(ResultStore::Open(Path("empty.db"), Identity()).Resumed());
    EXPECT_NO_THROW(ResultStore::Verify(Path("empty.db")));
  }
  // A valid store to damage: big enough to span many pages.
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, Sample());
    store.WriteAgent(0, 0, 2, Named("bulk"));
    store.WriteTrials(0, 0, "bulk", 0, Trials(0, 3000));
  }
  ResultStore::Verify(Path());  // the writer checkpointed and removed its WAL on close
  ASSERT_FALSE(fs::exists(Path() + "-wal"));
  const std::string good = Bytes(Path());
  ASSERT_GT(good.size(), 40000u);
  std::ofstream(Path("truncated.db"), std::ios::binary) << good.substr(0, good.size() / 2);
  refused(Path("truncated.db"), "refused");
  std::string garbled = good;
  for (std::size_t i = 4096 * 3; i < 4096 * 5; ++i) garbled[i] = static_cast<char>(i * 7919 % 251);
  std::ofstream(Path("garbled.db"), std::ios::binary) << garbled;
  refused(Path("garbled.db"), "refused");
}

TEST_F(StoreTest, SqliteFileWithoutMetaIsRefused) {
  // A store whose meta row is gone is someone else's SQLite file; rewrite the format through a
  // legitimate store to make one (the store's own connection is the only SQLite user we have).
  { ResultStore::Open(Path(), Identity()); }
  // Flip the format text in place: same length, so the file stays a valid database.
  std::string bytes = Bytes(Path());
  const std::size_t at = bytes.find("mmrl-results");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 12, "other-format");
  std::ofstream(Path("other.db"), std::ios::binary) << bytes;
  const std::string before = Bytes(Path("other.db"));
  const std::string message = ErrorOf([&] { ResultStore::Open(Path("other.db"), Identity()); });
  EXPECT_NE(message.find("not an mmrl results store"), std::string::npos) << message;
  EXPECT_EQ(Bytes(Path("other.db")), before);
}

TEST_F(StoreTest, UniqueKeyIsEnforced) {
  auto store = ResultStore::Open(Path(), Identity());
  store.WritePoint({0, "base", {}});
  store.WriteAgent(0, 0, 0, Named("multi"));
  store.WriteTrials(0, 0, "multi", 0, Trials(0, 5));
  store.WriteTrials(0, 0, "multi", 2, Trials(2, 3));  // identical: no-op
  EXPECT_EQ(store.ReadTrials(0, 0, "multi").size(), 5u);
  auto changed = Trials(3, 4);
  changed[0].steps += 1;  // trial 3 differs; trials 5, 6 are new
  const std::string message = ErrorOf([&] { store.WriteTrials(0, 0, "multi", 3, changed); });
  EXPECT_NE(message.find("trial 3 is stored with different content"), std::string::npos) << message;
  EXPECT_EQ(store.TrialsDone(0, 0, "multi"), 5) << "the refused block must leave nothing behind";
  EXPECT_EQ(store.ReadTrials(0, 0, "multi")[3].steps, Trial(3).steps);

  DiagnosticsRecord d;
  d.steps = 3;
  store.WriteDiagnostics(0, 0, "multi", d);
  store.WriteDiagnostics(0, 0, "multi", d);
  d.steps = 4;
  EXPECT_THROW(store.WriteDiagnostics(0, 0, "multi", d), StoreError);
  store.WriteModel(0, 0, "k", "a");
  EXPECT_THROW(store.WriteModel(0, 0, "k", "b"), StoreError);
  EXPECT_THROW(store.WritePoint({0, "other", {}}), StoreError);
  EXPECT_THROW(store.WriteAgent(0, 0, 0, Named("random")), StoreError);
}

// The kill -9 test at store level: a child process writes blocks of trials, one transaction
// each, and is killed with SIGKILL while writing; the store then holds only whole blocks.
TEST_F(StoreTest, KillDuringWritesLeavesOnlyWholeBlocks) {
  constexpr int kBlock = 500;
  { ResultStore::Open(Path(), Identity()).WritePoint({0, "base", {}}); }
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(pipe_fd[0]);
    try {
      auto store = ResultStore::Open(Path(), Identity());
      store.WriteAgent(0, 0, 0, Named("multi"));
      for (int block = 0;; ++block) {
        store.WriteTrials(0, 0, "multi", block * kBlock, Trials(block * kBlock, kBlock));
        const char c = 'b';
        if (write(pipe_fd[1], &c, 1) != 1) _exit(3);
      }
    } catch (...) {
      _exit(2);
    }
  }
  close(pipe_fd[1]);
  int committed = 0;
  char c = 0;
  while (committed < 4 && read(pipe_fd[0], &c, 1) == 1) ++committed;
  usleep(3000);  // most likely inside the next block's transaction
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  close(pipe_fd[0]);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child exited with status " << status;
  ASSERT_EQ(committed, 4) << "the child did not commit blocks";

  ResultStore::Verify(Path());  // quick_check passes
  auto store = ResultStore::Open(Path(), Identity());
  const int done = store.TrialsDone(0, 0, "multi");
  EXPECT_GE(done, committed * kBlock) << "a committed block was lost";
  EXPECT_EQ(done % kBlock, 0) << "a block was stored in part";
  const auto trials = store.ReadTrials(0, 0, "multi");
  ASSERT_EQ(static_cast<int>(trials.size()), done);
  for (int i = 0; i < done; ++i) ASSERT_EQ(trials[i].seed, Trial(i).seed) << i;
  // The run carries on where it stopped.
  store.WriteTrials(0, 0, "multi", done, Trials(done, kBlock));
  EXPECT_EQ(store.TrialsDone(0, 0, "multi"), done + kBlock);
}

TEST(DiffConfigDumps, NamesChangedAddedAndRemovedKeys) {
  EXPECT_EQ(DiffConfigDumps("a: 1\nb: 2\n", "a: 1\nb: 2\n"), "");
  EXPECT_EQ(DiffConfigDumps("a: 1\nb: 2\nc: x\n", "a: 1\nb: 3\nd: y\n"), "b: 2 -> 3\nc: x -> (absent)\nd: (absent) -> y\n");
}

}  // namespace
}  // namespace mmrl::bench
