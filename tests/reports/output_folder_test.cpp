// The one rule for the folders mmrl writes: new, empty or marked as mmrl's, never an arbitrary
// existing folder unless forced; a writer killed midway leaves INCOMPLETE.txt behind.
#include "reports/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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
  std::ofstream(root / "older" / "sweep.json") << "{}";
  EXPECT_EQ(ErrorOf((root / "older").string()), "");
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

}  // namespace
}  // namespace mmrl::reports
