// The results store under damage and age: older schema versions read as they are and upgraded only
// to write, rows changed behind its back refused, foreign and damaged files left untouched, a kill
// mid-write leaving only whole blocks.
#include "bench/store/result_store.h"
#include "bench/store/table_sums.h"

#include <gtest/gtest.h>

#include "tests/bench/store/store_fixture.h"

namespace mmrl::bench::store_test {
namespace {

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
    db.Exec(
        "DROP TABLE stops; DROP TABLE trial_sums; DROP TABLE self_assignments; DROP TABLE row_sums; UPDATE meta SET "
        "value = '1' WHERE key = "
        "'schema_version';");
  }
  const auto version = [&] {
    sql::Database db(Path(), sql::Database::Mode::kReadOnly);
    auto v = db.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
    v.Step();
    return v.TextAt(0);
  };
  // Checkpointed, so the bytes of the file are all of the store.
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("PRAGMA wal_checkpoint(TRUNCATE);");
  }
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
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("PRAGMA wal_checkpoint(TRUNCATE);");
  }
  EXPECT_EQ(version(), "1") << "neither reading nor a refused run upgrades it";
  EXPECT_EQ(Bytes(Path()), before) << "left untouched";
  {
    ResultStore::Open(Path(), RunIdentity{"another", "", "x: 1\n", 1, "", "r", 1});
    EXPECT_EQ(version(), "6") << "a new run accepted into it upgrades it too";
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec(
        "DROP TABLE stops; DROP TABLE trial_sums; DROP TABLE self_assignments; DROP TABLE row_sums; UPDATE meta SET "
        "value = '1' WHERE key = "
        "'schema_version';");
  }
  {
    auto store = ResultStore::Open(Path(), Identity());
    EXPECT_EQ(version(), "6");
    EXPECT_EQ(Text(store.ReadPoint(0)), Text(sample)) << "every row kept";
    const records::StopRecord stop{"random", 0.05, 5, 10, 42.0, 9, 1, true};
    store.WriteStop(0, 1, "multi", stop);
    store.WriteStop(0, 1, "multi", stop);  // the same again: a no-op
    records::StopRecord changed = stop;
    changed.trials = 5;
    EXPECT_NE(ErrorOf([&] {
                store.WriteStop(0, 1, "multi", changed);
              }).find("adaptive stop is stored with different content"),
              std::string::npos);
    EXPECT_EQ(store.ReadStop(0, 1, "multi")->trials, 10);
    records::LearnSeedRecord self_seed;  // the upgrade made the self_assignments table too
    self_seed.index = 7;
    self_seed.self_assignment = records::SelfAssignmentRecord{};
    self_seed.self_assignment->modules = 2;
    self_seed.self_assignment->module_transitions = {3, 1};
    self_seed.self_assignment->majority = {0, 0};
    self_seed.self_assignment->purity = {1.0, 1.0};
    store.WriteLearnSeed(0, self_seed);
    const RunRecord back = store.ReadPoint(0);
    ASSERT_EQ(back.learn_seeds.back().index, 7);
    ASSERT_TRUE(back.learn_seeds.back().self_assignment);
    EXPECT_EQ(back.learn_seeds.back().self_assignment->modules, 2);
    EXPECT_FALSE(store.ReadStop(0, 0, "multi").has_value());
  }
  {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec("UPDATE meta SET value = '7' WHERE key = 'schema_version';");
  }
  EXPECT_NE(
      ErrorOf([&] { ResultStore::OpenExisting(Path()); }).find("schema version '7', this binary reads versions 1 to 6"),
      std::string::npos);
}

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
  tamper(
      "INSERT INTO trials SELECT run, point, learn_seed, agent, 50, seed, outcome, success, steps, collided, "
      "final_ball_distance, final_opponent_distance FROM trials WHERE learn_seed = 0 AND agent = 'multi' AND "
      "trial_index = 0");
  EXPECT_NE(refusal().find("point 0, learn seed 0, agent 'multi': its 11 trial rows"), std::string::npos)
      << "a row added: " << refusal();
  tamper("DELETE FROM trials WHERE trial_index = 50");
  tamper("UPDATE trial_sums SET checksum = 'zz' WHERE learn_seed = 0 AND agent = 'random'");
  EXPECT_NE(refusal().find("trial checksum: 'zz' is not 16 hex digits"), std::string::npos) << refusal();
  tamper("DELETE FROM trial_sums WHERE learn_seed = 0");
  EXPECT_NE(refusal().find("point 0, learn seed 0, agent"), std::string::npos) << refusal();
  EXPECT_NE(refusal().find("none stored"), std::string::npos) << refusal();
}

// Every other table is summed too (row_sums), scope by scope: a row edited, deleted or added, a
// self-assignment's lists emptied, or a model swapped from another learning seed is refused
// naming the store, the table and the scope, before anything is reported or used. A store of
// version 5 gets its sums on the upgrade, and is verified from then on.
TEST_F(StoreTest, OtherTablesChangedBehindTheStoresBackAreRefusedNamingTheTable) {
  const RunRecord sample = Sample();
  {
    auto store = ResultStore::Open(Path(), Identity());
    Write(store, sample);
    store.WriteModel(0, 0, "experience", std::string(1000, 'a'));
    store.WriteModel(0, 1, "experience", std::string(1000, 'b'));
  }
  auto tamper = [&](const std::string& sql_text) {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    db.Exec(sql_text);
  };
  auto refusal = [&] { return ErrorOf([&] { ResultStore::OpenExisting(Path()).ReadPoint(0); }); };
  ASSERT_EQ(refusal(), "");
  tamper("UPDATE self_assignments SET majority = '[]' WHERE learn_seed = 1");
  EXPECT_NE(refusal().find(Path() + ": table self_assignments, point 0, learning seed 1: its rows were changed"),
            std::string::npos)
      << refusal();
  tamper("UPDATE self_assignments SET majority = '[2,0]' WHERE learn_seed = 1");
  EXPECT_EQ(refusal(), "") << "put back as it was";
  // A row whose checksum agrees but whose lists do not fit its module count (as a build with a
  // bug would write it) is refused by what it says, not reported.
  auto resum = [&] {
    sql::Database db(Path(), sql::Database::Mode::kReadWrite);
    mmrl::bench::sums::ResumAll(db, -1);
  };
  tamper("UPDATE self_assignments SET majority = '[2]' WHERE learn_seed = 1");
  resum();
  EXPECT_NE(refusal().find("table self_assignments, point 0, learning seed 1: 2 modules but 2 module_transitions, 1 "
                           "majority"),
            std::string::npos)
      << refusal();
  tamper("UPDATE self_assignments SET majority = '[2,7]' WHERE learn_seed = 1");
  resum();
  EXPECT_NE(refusal().find("module 1's majority behaviour is 7"), std::string::npos) << refusal();
  tamper("UPDATE self_assignments SET majority = '[2,0]' WHERE learn_seed = 1");
  resum();
  ASSERT_EQ(refusal(), "");
  std::string description;
  {
    sql::Database db(Path(), sql::Database::Mode::kReadOnly);
    auto q = db.Prepare("SELECT description FROM agents WHERE learn_seed = 0 AND agent = 'random'");
    ASSERT_TRUE(q.Step());
    description = q.TextAt(0);
  }
  tamper("UPDATE agents SET description = 'edited' WHERE learn_seed = 0 AND agent = 'random'");
  EXPECT_NE(refusal().find("table agents, point 0, learning seed 0"), std::string::npos) << refusal();
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), Identity()); }).find("table agents"), std::string::npos)
      << "nor resumed";
  tamper("UPDATE agents SET description = '" + description + "' WHERE learn_seed = 0 AND agent = 'random'");
  tamper("DELETE FROM plans WHERE learn_seed = 1");
  EXPECT_NE(refusal().find("table plans, point 0, learning seed 1: its 2 rows were deleted"), std::string::npos)
      << refusal();
  tamper("DELETE FROM row_sums WHERE tbl = 'plans' AND learn_seed = 1");
  EXPECT_EQ(refusal(), "") << "rows and sums both gone: nothing left that lies (the plan check finds the gap)";
  tamper("UPDATE runs SET config_dump = config_dump || 'eval.trials: 1' || char(10)");
  EXPECT_NE(refusal().find("table runs: its rows were changed"), std::string::npos) << refusal();
  tamper("UPDATE runs SET config_dump = replace(config_dump, 'eval.trials: 1' || char(10), '')");
  ASSERT_EQ(refusal(), "");
  // A model swapped from another learning seed: its bytes are those of a real model, not this one's.
  tamper("UPDATE models SET blob = (SELECT blob FROM models WHERE learn_seed = 1) WHERE learn_seed = 0");
  const std::string swapped = ErrorOf([&] { ResultStore::OpenExisting(Path()).ReadModel(0, 0, "experience"); });
  EXPECT_NE(swapped.find("table models, point 0, learning seed 0"), std::string::npos) << swapped;
  EXPECT_EQ(ErrorOf([&] { ResultStore::OpenExisting(Path()).ReadModel(0, 1, "experience"); }), "");
  // A version-5 store (no row_sums): read as it is; its sums are made when it is next written.
  tamper("UPDATE models SET blob = (SELECT blob FROM models WHERE learn_seed = 1 AND point = 0) WHERE learn_seed = 0");
  tamper("DROP TABLE row_sums; UPDATE meta SET value = '5' WHERE key = 'schema_version'");
  EXPECT_EQ(refusal(), "");
  { auto store = ResultStore::Open(Path(), Identity()); }
  tamper("UPDATE learn_seeds SET heldout_transitions = heldout_transitions + 1 WHERE learn_seed = 0");
  EXPECT_NE(refusal().find("table learn_seeds, point 0, learning seed 0"), std::string::npos) << refusal();
  tamper("UPDATE learn_seeds SET heldout_transitions = heldout_transitions - 1 WHERE learn_seed = 0");
  ASSERT_EQ(refusal(), "");
  // A store from before a record gained a field (its column absent, its sums made without it):
  // read as it is, and when upgraded the new column enters the sums of the rows stored.
  tamper("ALTER TABLE plans DROP COLUMN residual");
  resum();
  EXPECT_EQ(refusal(), "") << "an older store is read as it is";
  { auto store = ResultStore::Open(Path(), Identity()); }
  EXPECT_EQ(refusal(), "") << "the upgrade's new column is in the sums";
}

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

}  // namespace
}  // namespace mmrl::bench::store_test
