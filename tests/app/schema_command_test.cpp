// `mmrl schema`: the records' declarations as JSON (read back here with yaml-cpp, a JSON reader)
// and as the Markdown of docs/records.md, which must equal it.
#include "app/schema_command.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iterator>

#include "common/records.h"

namespace mmrl::app {
namespace {

TEST(Schema, TheJsonListsEveryDeclaredFieldInOrder) {
  const YAML::Node schema = YAML::Load(SchemaText());
  const YAML::Node trial = schema["records"]["TrialRecord"]["fields"];
  ASSERT_TRUE(trial.IsSequence());
  std::vector<std::string> declared;
  records::ForEachField<records::TrialRecord>(
      [&](const char* name, auto, const records::Col&) { declared.emplace_back(name); });
  ASSERT_EQ(trial.size(), declared.size());
  for (std::size_t i = 0; i < declared.size(); ++i) EXPECT_EQ(trial[i]["name"].as<std::string>(), declared[i]);
  EXPECT_EQ(trial[0]["type"].as<std::string>(), "integer");
  EXPECT_EQ(trial[1]["type"].as<std::string>(), "text");
  EXPECT_FALSE(trial[2]["csv"].as<bool>()) << "success follows from the outcome";
  EXPECT_EQ(trial[5]["unit"].as<std::string>(), "m");
  // Nested records carry their fields: an agent's trials are TrialRecords.
  bool found = false;
  for (const auto& f : schema["records"]["AgentRecord"]["fields"]) {
    if (f["name"].as<std::string>() != "trials") continue;
    found = true;
    EXPECT_EQ(f["type"].as<std::string>(), "list of record");
    EXPECT_EQ(f["fields"].size(), declared.size());
  }
  EXPECT_TRUE(found);
  // Only what a CSV writes says csv; an inline record's fields name their prefixed store columns.
  for (const auto& f : schema["records"]["AgentRecord"]["fields"]) {
    EXPECT_FALSE(f["csv"].as<bool>()) << f["name"].as<std::string>() << ": no CSV carries agent records";
    if (f["name"].as<std::string>() != "paper") continue;
    EXPECT_TRUE(f["column"].IsNull()) << "a record has columns of its own";
    EXPECT_EQ(f["fields"][0]["column"].as<std::string>(), "paper_successes");
  }
  EXPECT_TRUE(schema["records"]["SelfAssignmentRecord"]) << "the self-assignment study reads it";
  EXPECT_TRUE(schema["records"]["UnitRow"]);
}

TEST(Schema, DocsRecordsMdIsTheToolsMarkdown) {
  std::ifstream in(std::string(MMRL_SOURCE_DIR) + "/docs/records.md");
  ASSERT_TRUE(in) << "docs/records.md is missing: mmrl schema --markdown > docs/records.md";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(page, SchemaMarkdown()) << "docs/records.md is stale: mmrl schema --markdown > docs/records.md";
}

}  // namespace
}  // namespace mmrl::app
