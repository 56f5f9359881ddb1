// The one rule for the folders mmrl writes: new, empty or marked as mmrl's, never an arbitrary
// existing folder unless forced; a writer killed midway leaves INCOMPLETE.txt behind.
#include "reports/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <utility>

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::string& dir, bool force = false) {
  try {
    CheckOutputFolder("--out", dir, force);
  } catch (const OutputFolderError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFolder, WritesOnlyNewEmptyOrMarkedFoldersUnlessForced) {
  const fs::path root = fs::temp_directory_path() / ("mmrl_output_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "empty");
  EXPECT_EQ(ErrorOf((root / "new" / "deeper").string()), "") << "created later, with its parents";
  EXPECT_EQ(ErrorOf((root / "empty").string()), "");
  fs::create_directories(root / "notes");
  std::ofstream(root / "notes" / "thesis.tex") << "precious";
  EXPECT_NE(ErrorOf((root / "notes").string()).find("not an mmrl output folder"), std::string::npos);
  EXPECT_NE(ErrorOf((root / "notes").string()).find("--force"), std::string::npos) << "says how to insist";
  EXPECT_EQ(ErrorOf((root / "notes").string(), true), "");
  EXPECT_NE(ErrorOf("/").find("--out /: "), std::string::npos) << "not mmrl's (as root), or not writable (as a user)";
  EXPECT_NE(ErrorOf((root / "notes" / "thesis.tex").string()).find("exists and is not a folder"), std::string::npos);
  EXPECT_NE(ErrorOf((root / "notes" / "thesis.tex" / "sub").string()).find("is not a folder"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("expected a folder"), std::string::npos);
  // A folder mmrl wrote is marked and may be written again; one an older mmrl wrote is known by its files.
  {
    OutputFolder out((root / "report").string(), "a test");
    EXPECT_TRUE(fs::exists(root / "report" / kIncompleteMark)) << "marked incomplete while written";
    out.Done();
  }
  EXPECT_TRUE(fs::exists(root / "report" / kOutputMarker));
  EXPECT_FALSE(fs::exists(root / "report" / kIncompleteMark));
  std::ofstream(root / "report" / "report.md") << "# old";
  EXPECT_EQ(ErrorOf((root / "report").string()), "");
  fs::create_directories(root / "older");
  std::ofstream(root / "older" / "sweep.md") << "# old";
  std::ofstream(root / "older" / "sweep.json")
      << R"({"name": "g", "base_config": "configs/paper.yaml", "revision": "70ea85293a44", "axes": ["gate.lambda"]})";
  EXPECT_EQ(ErrorOf((root / "older").string()), "");
  fs::create_directories(root / "store");
  std::ofstream(root / "store" / "results.db") << std::string("SQLite format 3\0", 16) << "...mmrl-results...";
  EXPECT_EQ(ErrorOf((root / "store").string()), "") << "a sweep killed before its first report";
  // A writer that stops midway (an exception; a kill is the same) leaves the mark.
  try {
    OutputFolder out((root / "killed").string(), "the report of run 'x'");
    throw std::runtime_error("stopped");
  } catch (const std::runtime_error&) {
  }
  std::ifstream mark(root / "killed" / kIncompleteMark);
  const std::string text((std::istreambuf_iterator<char>(mark)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("the report of run 'x'"), std::string::npos) << text;
  EXPECT_NE(text.find("the command was interrupted"), std::string::npos) << text;
  fs::remove_all(root);
}

// Ownership is proved by what mmrl wrote, never by file names a user's files can share: a folder
// holding the user's own report.md and summary.json, sweep.md and sweep.json, trials.csv and
// stops.csv, or an SQLite file of theirs named results.db is not mmrl's.
TEST(OutputFolder, FileNamesAloneDoNotMakeAFolderMmrls) {
  const fs::path root = fs::temp_directory_path() / ("mmrl_output_names_" + std::to_string(getpid()));
  fs::remove_all(root);
  const auto user_folder = [&](const std::string& name,
                               std::initializer_list<std::pair<const char*, std::string>> files) {
    fs::create_directories(root / name);
    std::ofstream(root / name / "chapter1.tex") << "precious";
    for (const auto& [file, text] : files) std::ofstream(root / name / file) << text;
    return (root / name).string();
  };
  const std::string sqlite = std::string("SQLite format 3\0", 16) + "CREATE TABLE t(x)";
  for (const std::string& dir :
       {user_folder("a", {{"report.md", "# My thesis"}, {"summary.json", R"({"title": "my thesis"})"}}),
        user_folder("b", {{"sweep.md", "# notes"}, {"sweep.json", "{}"}}),
        user_folder("c", {{"trials.csv", "subject,score\n"}, {"stops.csv", "bus,time\n"}}),
        user_folder("d", {{"results.db", sqlite}}), user_folder("e", {{"shard-0-of-2.db", sqlite}})}) {
    EXPECT_NE(ErrorOf(dir).find("not an mmrl output folder"), std::string::npos) << dir;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace mmrl::reports
