#include "reports/subprocess.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "reports/report_writer.h"
#include "reports/summary.h"

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

// Defect 1: arguments reach the program verbatim; no shell ever interprets them.
TEST(RunProgram, ArgumentsAreNeverInterpretedByAShell) {
  const fs::path mark = fs::temp_directory_path() / "mmrl_pwned_mark";
  fs::remove(mark);
  const std::string nasty = "x'; touch " + mark.string() + "; echo '$(touch " + mark.string() + ")";
  const ProgramResult r = RunProgram({"/bin/echo", nasty});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, nasty + "\n");
  EXPECT_FALSE(fs::exists(mark));
}

TEST(RunProgram, ReportsExitCodesAndMissingPrograms) {
  EXPECT_EQ(RunProgram({"/bin/sh", "-c", "exit 3"}).exit_code, 3);
  const ProgramResult missing = RunProgram({"/nonexistent/program"});
  EXPECT_NE(missing.exit_code, 0);
}

// The report's figures run through the same path: an output folder named like a shell attack is
// just a folder, the figures get drawn into it, and no command runs.
TEST(WriteReport, OutputFolderWithShellCharactersIsJustAFolder) {
  const fs::path mark = fs::temp_directory_path() / "mmrl_pwned_mark2";
  fs::remove(mark);
  const fs::path dir =
      fs::temp_directory_path() / ("mmrl out'; touch " + mark.string() + "; '$(touch " + mark.string() + ")");
  fs::remove_all(dir);
  RunRecord r;
  r.name = "tiny";
  r.field_width = 3;
  r.field_length = 4;
  r.control_period = 0.033;
  AgentRecord a;
  a.name = "random";
  for (int i = 0; i < 5; ++i)
    a.trials.push_back({static_cast<std::uint64_t>(i), "timeout", false, 300, false, 1.0, 1.0});
  r.learn_seeds.push_back({});
  r.learn_seeds[0].agents.push_back(a);
  const ReportFiles files = WriteReport(r, Summarise(r), dir.string());
  EXPECT_TRUE(files.figures) << files.figure_message;
  EXPECT_TRUE(fs::exists(dir / "success_rates.png"));
  EXPECT_FALSE(fs::exists(mark));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mmrl::reports
