// The store's tables made from the records' declarations: a record goes in and comes back field
// for field, an inline optional record is NULL columns when absent, a table of an older store gains
// the declared columns it lacks (its rows read the defaults), a column missing from a file opened
// only to read reads as its default, and the trial checksum is the one schema-4 stores hold.
#include "bench/store/record_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "bench/store/trial_sums.h"

namespace mmrl::bench {
namespace {

namespace fs = std::filesystem;

// A record with every kind of stored field.
struct Toy {
  int count = 0;
  double value = 0.0;
  double seconds = 0.0;
  std::string label;
  bool flag = false;
  std::vector<int> list;
  std::vector<std::vector<double>> matrix;
  std::optional<records::PublishedRate> paper;
  std::vector<records::TrialRecord> children;  // another table's rows: not a column here

  template <class V>
  static void Fields(V& v) {
    using records::Col;
    v("count", &Toy::count, Col("a whole number"));
    v("value", &Toy::value, Col("a real, NaN when missing"));
    v("seconds", &Toy::seconds, Col("a real, 0 when missing").OrZero());
    v("label", &Toy::label, Col("text").Column("toy_label"));
    v("flag", &Toy::flag, Col("a bool"));
    v("list", &Toy::list, Col("a list (JSON)"));
    v("matrix", &Toy::matrix, Col("a matrix (JSON)"));
    v("paper", &Toy::paper, Col("an inline optional record").Inline());
    v("children", &Toy::children, Col("rows of another table"));
  }
};

class RecordTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("mmrl_record_table_" + std::to_string(getpid()) + ".db")).string();
    fs::remove(path_);
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
};

std::vector<Toy> ReadAll(sql::Database& db, const RecordTable<Toy>& t) {
  auto s = db.Prepare("SELECT " + t.SelectList(db) + " FROM toys ORDER BY k");
  std::vector<Toy> out;
  while (s.Step()) t.Read(s, 0, out.emplace_back());
  return out;
}

TEST_F(RecordTableTest, ARecordGoesInAndComesBackFieldForField) {
  const RecordTable<Toy> t("toys", {"k INTEGER NOT NULL"}, "PRIMARY KEY (k)");
  std::vector<std::string> names;
  for (const auto& c : t.Columns()) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"count", "value", "seconds", "toy_label", "flag", "list", "matrix",
                                             "paper_successes", "paper_trials"}));
  sql::Database db(path_, sql::Database::Mode::kCreate);
  db.Exec(t.CreateSql());
  Toy a;
  a.count = -7, a.value = 0.1 + 0.2, a.seconds = 2.5, a.label = "it's", a.flag = true, a.list = {3, 1, 2};
  a.matrix = {{1.5, -0.0}, {}, {std::nextafter(1.0, 2.0)}}, a.paper = records::PublishedRate{61, 100};
  Toy b;  // defaults, NaN, no paper
  b.value = std::numeric_limits<double>::quiet_NaN();
  auto insert = db.Prepare(t.InsertSql({"k"}));
  int k = 0;
  for (const Toy* toy : {&a, &b}) {
    insert.BindInt(1, k++);
    t.Bind(insert, 2, *toy);
    insert.Run();
  }
  const std::vector<Toy> back = ReadAll(db, t);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(records::Same(back[0], a));
  EXPECT_TRUE(records::Same(back[1], b)) << "NaN and an absent inline record come back as they went";
  EXPECT_FALSE(back[1].paper.has_value());
  auto nulls = db.Prepare("SELECT paper_successes IS NULL AND paper_trials IS NULL FROM toys WHERE k = 1");
  ASSERT_TRUE(nulls.Step());
  EXPECT_EQ(nulls.IntAt(0), 1);
}

TEST_F(RecordTableTest, AnOlderTableGainsTheDeclaredColumnsAndItsRowsReadTheDefaults) {
  const RecordTable<Toy> t("toys", {"k INTEGER NOT NULL"}, "PRIMARY KEY (k)");
  {
    sql::Database db(path_, sql::Database::Mode::kCreate);
    db.Exec(
        "CREATE TABLE toys (k INTEGER NOT NULL, count INTEGER NOT NULL, toy_label TEXT NOT NULL, PRIMARY KEY (k));");
    db.Exec("INSERT INTO toys (k, count, toy_label) VALUES (0, 4, 'old');");
  }
  {  // read as it is: the missing columns read as their defaults
    sql::Database db(path_, sql::Database::Mode::kReadOnly);
    const std::vector<Toy> back = ReadAll(db, t);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].count, 4);
    EXPECT_EQ(back[0].label, "old");
    EXPECT_TRUE(std::isnan(back[0].value));
    EXPECT_EQ(back[0].seconds, 0.0) << "declared OrZero";
    EXPECT_TRUE(back[0].list.empty());
    EXPECT_FALSE(back[0].paper.has_value());
  }
  sql::Database db(path_, sql::Database::Mode::kReadWrite);
  t.AddMissingColumns(db);
  auto cols = db.Prepare("SELECT count(*) FROM pragma_table_info('toys')");
  ASSERT_TRUE(cols.Step());
  EXPECT_EQ(cols.IntAt(0), 1 + static_cast<std::int64_t>(t.Columns().size()));
  t.AddMissingColumns(db);  // again: nothing to add
  Toy fresh;
  fresh.count = 9, fresh.list = {1};
  auto insert = db.Prepare(t.InsertSql({"k"}));
  insert.BindInt(1, 1);
  t.Bind(insert, 2, fresh);
  insert.Run();
  const std::vector<Toy> back = ReadAll(db, t);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].label, "old");
  EXPECT_TRUE(back[0].list.empty()) << "the old row got the column's default '[]'";
  EXPECT_TRUE(records::Same(back[1], fresh));
}

TEST_F(RecordTableTest, ABadJsonListIsAnErrorNamingTheColumn) {
  const RecordTable<Toy> t("toys", {"k INTEGER NOT NULL"}, "PRIMARY KEY (k)");
  sql::Database db(path_, sql::Database::Mode::kCreate);
  db.Exec(t.CreateSql());
  db.Exec("INSERT INTO toys (k, list) VALUES (0, '[1, oops]');");
  try {
    ReadAll(db, t);
    FAIL() << "a bad list was read";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("toys.list"), std::string::npos) << e.what();
  }
}

// The checksum over the declared trial fields is the one the store wrote before the fields were
// declared (values computed with the schema-4 code): stores in the wild still verify.
TEST(TrialRowHash, IsTheChecksumSchemaFourStoresHold) {
  const records::TrialRecord a{0xfedcba9876543210ull, "caught", true, 117, false, 0.1 + 0.2, 1.5};
  const records::TrialRecord b{3, "collided", false, 9, true, std::numeric_limits<double>::quiet_NaN(), -0.0};
  EXPECT_EQ(SumHex(TrialRowHash(7, a)), "43bae4f96c326560");
  EXPECT_EQ(SumHex(TrialRowHash(0, b)), "6108e891f4253324");
}

}  // namespace
}  // namespace mmrl::bench
