// Fault injection on the real tool: `mmrl sweep` killed with SIGKILL while it writes its store,
// then the same command again, must end with exactly the rows of an uninterrupted sweep; a store
// with other settings is refused and left as it was.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "bench/store/result_store.h"
#include "reports/subprocess.h"

namespace mmrl::app {
namespace {

namespace fs = std::filesystem;

const std::string kTool = std::string(MMRL_BINARY_DIR) + "/mmrl";

std::vector<std::string> SweepArgs(const fs::path& out, bool adaptive = false) {
  std::vector<std::string> args = {kTool,
                                   "sweep",
                                   std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml",
                                   "gate.lambda=5,40",
                                   "gate.window=4,20",
                                   "learn.seeds=2",
                                   "eval.trials=150",
                                   "explore.episodes=200",
                                   "explore.heldout_episodes=20",
                                   "eval.agents=[multi-module,one-module,fixed-stop,shuffled-gate,random]",
                                   "--out",
                                   out.string(),
                                   "-j",
                                   "2"};
  if (adaptive) {  // gated units stop early against random, so units end at different trial counts
    // (without shuffled-gate, which would keep multi-module's budget whole)
    args[9] = "eval.agents=[multi-module,one-module,fixed-stop,likelihood-gate,random]";
    for (const char* a : {"eval.adaptive.enabled=true", "eval.adaptive.baseline=random", "eval.adaptive.block=10"})
      args.push_back(a);
  }
  return args;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

long StoredTrials(const fs::path& db) {
  try {
    long n = 0;
    for (const auto& c : bench::ResultStore::OpenExisting(db.string()).TrialCounts()) n += c.done;
    return n;
  } catch (const std::exception&) {
    return 0;  // not created yet
  }
}

// Runs the sweep whole, then again killed with SIGKILL midway and rerun, and checks that both
// stores hold the same rows, table by table. Leaves the command of the killed-and-resumed sweep in args_out.
void KillAndResume(const fs::path& root, bool adaptive, std::vector<std::string>& args_out) {
  fs::remove_all(root);
  const auto whole = reports::RunProgram(SweepArgs(root / "whole", adaptive));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_EQ(whole.output.find(
                "adaptive budgets: multi-module, likelihood-gate stop a learning seed once decided against random") !=
                std::string::npos,
            adaptive)
      << "the sweep says up front which agents may stop: " << whole.output;
  ASSERT_EQ(reports::RunProgram(
                {kTool, "export", (root / "whole" / "results.db").string(), "--csv", (root / "whole_csv").string()})
                .exit_code,
            0);
  const long total = StoredTrials(root / "whole" / "results.db");
  if (!adaptive) EXPECT_EQ(total, 4L * 2 * 5 * 150) << "every unit of every point is stored";
  if (adaptive) EXPECT_LT(total, 4L * 2 * 5 * 150) << "some gated unit stopped early";

  // The same sweep, killed with SIGKILL once some units are stored but not all.
  const fs::path db = root / "killed" / "results.db";
  const std::vector<std::string> args = SweepArgs(root / "killed", adaptive);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  long seen = 0;
  while ((seen = StoredTrials(db)) < total / 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed (" << seen << " trials stored)";
  const long after_kill = StoredTrials(db);
  EXPECT_GT(after_kill, 0);
  EXPECT_LT(after_kill, total) << "killed midway";
  EXPECT_NO_THROW(bench::ResultStore::Verify(db.string())) << "the store is intact after SIGKILL";
  const auto early = reports::RunProgram({kTool, "report", db.string(), "--out", (root / "early").string()});
  EXPECT_EQ(early.exit_code, 2) << early.output;
  EXPECT_NE(early.output.find("unfinished"), std::string::npos) << early.output;

  // The same command again resumes and completes.
  const auto resumed = reports::RunProgram(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("back from the store"), std::string::npos);
  ASSERT_EQ(reports::RunProgram({kTool, "export", db.string(), "--csv", (root / "killed_csv").string()}).exit_code, 0);
  EXPECT_EQ(Slurp(root / "killed_csv" / "trials.csv"), Slurp(root / "whole_csv" / "trials.csv"))
      << "the resumed sweep holds exactly the uninterrupted sweep's rows";
  EXPECT_EQ(Slurp(root / "killed_csv" / "stops.csv"), Slurp(root / "whole_csv" / "stops.csv"));
  EXPECT_EQ(Slurp(root / "whole_csv" / "stops.csv").find("\n") + 1 < Slurp(root / "whole_csv" / "stops.csv").size(),
            adaptive)
      << "stops.csv has rows exactly when the sweep ran with adaptive budgets";
  // Every other table too (all but timings and timestamps), through the sqlite3 shell.
  for (const char* query :
       {"SELECT point, learn_seed, agent, steps, correct, confusion, entropy_sum, entropy_steps, disagree, costly "
        "FROM diagnostics ORDER BY point, learn_seed, agent",
        "SELECT * FROM latencies ORDER BY 1, 2, 3, 4, 5",
        "SELECT point, learn_seed, module_index, name, iterations, sweeps, converged, residual FROM plans ORDER BY 1, "
        "2, 3",
        "SELECT point, learn_seed, explored_transitions, heldout_transitions, cross_logloss FROM learn_seeds ORDER BY "
        "1, 2",
        "SELECT point, learn_seed, agent_index, agent, agent_group, gated FROM agents ORDER BY 1, 2, 3",
        "SELECT point, learn_seed, key, length(blob), hex(substr(blob, 1, 64)) FROM models ORDER BY 1, 2, 3",
        "SELECT point, learn_seed, agent, baseline, alpha, block, trials, e_value, agent_wins, baseline_wins, decided "
        "FROM stops ORDER BY 1, 2, 3"}) {
    const auto a = reports::RunProgram({"/usr/bin/sqlite3", db.string(), query});
    const auto b = reports::RunProgram({"/usr/bin/sqlite3", (root / "whole" / "results.db").string(), query});
    ASSERT_EQ(a.exit_code, 0) << a.output;
    EXPECT_EQ(b.output.empty(), !adaptive && std::string(query).find("FROM stops") != std::string::npos) << query;
    EXPECT_EQ(a.output, b.output) << query;
  }
  args_out = args;
}

TEST(SweepResume, KilledMidwayThenRerunEndsWithTheRowsOfAnUninterruptedSweep) {
  ASSERT_TRUE(fs::exists(kTool)) << kTool;
  ASSERT_TRUE(fs::exists("/usr/bin/sqlite3")) << "the sqlite3 shell is missing: run ./scripts/setup.sh";
  const fs::path root = fs::temp_directory_path() / "mmrl_sweep_resume";
  std::vector<std::string> args;
  KillAndResume(root, false, args);
  ASSERT_FALSE(args.empty());
  const fs::path db = root / "killed" / "results.db";

  // Resuming with a changed setting is refused, naming it, and the store is left as it was.
  const std::string before = Slurp(db);
  std::vector<std::string> changed = args;
  changed[7] = "explore.episodes=300";
  const auto refused = reports::RunProgram(changed);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("explore.episodes: 200 -> 300"), std::string::npos) << refused.output;
  EXPECT_EQ(Slurp(db), before);

  // A file that is not a store is refused and left untouched.
  const fs::path text = root / "notes.db";
  std::ofstream(text) << "not a database\n";
  std::vector<std::string> onto = args;
  onto.push_back("--db");
  onto.push_back(text.string());
  const auto foreign = reports::RunProgram(onto);
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_EQ(Slurp(text), "not a database\n");
  // So is `mmrl run --db` onto it, before any work (no report written).
  const auto run = reports::RunProgram({kTool, "run", std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml", "--db",
                                        text.string(), "--out", (root / "run").string()});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_FALSE(fs::exists(root / "run" / "trials.csv")) << "refused before any work";
  EXPECT_EQ(Slurp(text), "not a database\n");
  fs::remove_all(root);
}

// With adaptive budgets units end at different trial counts: a stopped unit is complete with the
// trials its stop names, so the killed sweep resumes to the same rows (stops included) and reports.
TEST(SweepResume, AdaptiveSweepKilledMidwayResumesToTheSameRowsAndReports) {
  ASSERT_TRUE(fs::exists(kTool)) << kTool;
  ASSERT_TRUE(fs::exists("/usr/bin/sqlite3")) << "the sqlite3 shell is missing: run ./scripts/setup.sh";
  const fs::path root = fs::temp_directory_path() / "mmrl_sweep_resume_adaptive";
  std::vector<std::string> args;
  KillAndResume(root, true, args);
  ASSERT_FALSE(args.empty());
  for (const char* which : {"killed", "whole"}) {
    const auto report = reports::RunProgram({kTool, "report", (root / which / "results.db").string(), "--out",
                                             (root / (std::string(which) + "_report")).string()});
    ASSERT_EQ(report.exit_code, 0) << report.output;
  }
  EXPECT_NE(Slurp(root / "killed_report" / "sweep.md").find("## Adaptive budgets"), std::string::npos);
  EXPECT_EQ(Slurp(root / "killed_report" / "sweep.csv"), Slurp(root / "whole_report" / "sweep.csv"))
      << "the same numbers as the uninterrupted sweep's report";
  fs::remove_all(root);
}

}  // namespace
}  // namespace mmrl::app
