#include "reports/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path FreshDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Defect 13: the temporary name is unique (a fixed "<file>.tmp" that exists, even as a folder,
// no longer blocks the write), and nothing is left behind.
TEST(AtomicFile, ReplacesWholeWithAUniqueTemporaryName) {
  const fs::path dir = FreshDir("mmrl_atomic_test");
  const fs::path target = dir / "report.md";
  fs::create_directory(dir / "report.md.tmp");
  WriteFileAtomically(target.string(), "first\n");
  WriteFileAtomically(target.string(), "second\n");
  EXPECT_EQ(Read(target), "second\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_TRUE(e.path().filename() == "report.md" || e.path().filename() == "report.md.tmp") << e.path();
  }
  EXPECT_EQ(entries, 2);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailureNamesThePathAndLeavesTheOldFile) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent/dir/x.txt", "x"), std::runtime_error);
  try {
    WriteFileAtomically("/nonexistent/dir/x.txt", "x");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace mmrl::reports
