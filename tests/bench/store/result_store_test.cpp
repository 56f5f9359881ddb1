// The results store: every record type round-trips, a resumed run reads back exactly what was
// written, a changed config is refused naming its keys.
#include "bench/store/result_store.h"

#include <gtest/gtest.h>

#include "tests/bench/store/store_fixture.h"

namespace mmrl::bench::store_test {
namespace {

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

// Every unit's trial rows carry a checksum written with them: a row edited (an outcome of

// "banana"), deleted or added behind the store's back is refused when read, naming the unit.

// Reading never changes the file, even one kept in rollback mode (opening to write would switch

// it to WAL); rows merged from a store written before checksums get theirs when merged.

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
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), newer); }).find("zeta.enabled: (absent) -> true"),
            std::string::npos)
      << "without defaults every absent key counts";
  // A dump the key-by-key comparison sees as equal (lines in another order) but whose hash differs
  // is still refused, new defaults or not.
  RunIdentity reordered = Identity();
  reordered.config_dump = "seed: 7\ngate.lambda: 20\ngate.window: 30\ntrials: 1000\nzeta.enabled: false\n";
  reordered.config_hash ^= 2;
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), reordered, options); }).find("config hash"), std::string::npos);
}

// A run stored while a setting still existed resumes when today's request says the same through
// the setting that replaced it, and is refused, naming the key, when it says something else.
TEST_F(StoreTest, RetiredSettingsReadAsTheirReplacement) {
  constexpr RetiredSetting kRetired[] = {{"synthetic.enabled: false", "world: field"},
                                         {"synthetic.enabled: true", "world: synthetic"}};
  RunIdentity old = Identity();
  old.config_dump = "gate.lambda: 20\ngate.window: 30\nseed: 7\nsynthetic.enabled: false\ntrials: 1000\n";
  { auto store = ResultStore::Open(Path(), old); }
  RunIdentity today = Identity();
  today.config_dump = "gate.lambda: 20\ngate.window: 30\nseed: 7\ntrials: 1000\nworld: field\n";
  today.config_hash ^= 4;
  StoreOptions options;
  options.retired = kRetired;
  EXPECT_TRUE(ResultStore::Open(Path(), today, options).Resumed());
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), today); }).find("synthetic.enabled: false -> (absent)"),
            std::string::npos)
      << "without the table the retired key is a change";
  today.config_dump = "gate.lambda: 20\ngate.window: 30\nseed: 7\ntrials: 1000\nworld: synthetic\n";
  EXPECT_NE(ErrorOf([&] { ResultStore::Open(Path(), today, options); }).find("world: field -> synthetic"),
            std::string::npos);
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

TEST(DiffConfigDumps, NamesChangedAddedAndRemovedKeys) {
  EXPECT_EQ(DiffConfigDumps("a: 1\nb: 2\n", "a: 1\nb: 2\n"), "");
  EXPECT_EQ(DiffConfigDumps("a: 1\nb: 2\nc: x\n", "a: 1\nb: 3\nd: y\n"),
            "b: 2 -> 3\nc: x -> (absent)\nd: (absent) -> y\n");
}

}  // namespace
}  // namespace mmrl::bench::store_test

namespace mmrl::bench::store_test {

// Group commit (MPI rank 0): writes inside a batch are visible on the connection at once, reach
// other readers only when the batch commits, and a write that fails inside a batch rolls back
// itself alone (a savepoint); a batch that is never committed (a crash) loses only its writes.
TEST_F(StoreTest, AGroupCommitIsOneTransactionOfWholeWrites) {
  {
    auto store = ResultStore::Open(Path(), Identity());
    store.WritePoint({0, "lambda=20", {"gate.lambda=20"}});
    store.WriteAgent(0, 0, 0, Named("multi"));
    store.WriteTrials(0, 0, "multi", 0, Trials(0, 5));  // committed alone
    const long before = store.Commits();
    store.BeginBatch();
    EXPECT_TRUE(store.InBatch());
    store.WriteAgent(0, 1, 0, Named("multi"));
    store.WriteTrials(0, 1, "multi", 0, Trials(0, 5));
    EXPECT_EQ(store.TrialsDone(0, 1, "multi"), 5) << "visible to the writer inside its batch";
    {
      auto other = ResultStore::OpenExisting(Path());
      EXPECT_EQ(other.TrialsDone(0, 1, "multi"), 0) << "not to another reader before the commit";
    }
    // A write that fails (a different agent at a stored position) rolls back alone.
    EXPECT_THROW(store.WriteAgent(0, 1, 0, Named("other")), StoreError);
    EXPECT_TRUE(store.InBatch());
    store.WriteAgent(0, 2, 0, Named("multi"));
    store.WriteTrials(0, 2, "multi", 0, Trials(0, 3));
    EXPECT_EQ(store.Commits(), before) << "nothing synced yet";
    store.CommitBatch();
    EXPECT_EQ(store.Commits(), before + 1) << "one commit for the whole batch";
    EXPECT_FALSE(store.InBatch());
    // A batch never committed: lost with the process, the rest kept.
    store.BeginBatch();
    store.WriteAgent(0, 3, 0, Named("multi"));
    store.WriteTrials(0, 3, "multi", 0, Trials(0, 5));
  }  // closed with the batch open: SQLite rolls it back
  auto reopened = ResultStore::OpenExisting(Path());
  EXPECT_EQ(reopened.TrialsDone(0, 0, "multi"), 5);
  EXPECT_EQ(reopened.TrialsDone(0, 1, "multi"), 5);
  EXPECT_EQ(reopened.TrialsDone(0, 2, "multi"), 3);
  EXPECT_EQ(reopened.TrialsDone(0, 3, "multi"), 0) << "the open batch is lost, and only it";
  EXPECT_NO_THROW(reopened.ReadTrials(0, 1, "multi")) << "its checksums were written in the batch too";
  EXPECT_NO_THROW(ResultStore::Verify(Path()));
}

}  // namespace mmrl::bench::store_test
