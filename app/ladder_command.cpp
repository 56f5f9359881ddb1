#include "app/ladder_command.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "app/identifiability_command.h"
#include "bench/config/config_error.h"
#include "bench/experiment/ladder.h"
#include "bench/experiment/provenance.h"
#include "bench/experiment/resources.h"
#include "bench/runner/progress.h"
#include "bench/runner/threads.h"
#include "reports/atomic_file.h"
#include "reports/output_folder.h"
#include "reports/report_parts.h"
#include "reports/subprocess.h"

namespace mmrl::app {
namespace {

namespace fs = std::filesystem;

std::string Joined(const std::vector<std::string>& names, const char* sep) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : sep) + n;
  return out.empty() ? "none" : out;
}

// A figure with its standard error, "0.425 (0.002)", and a mark when it has not settled.
std::string WithSe(const core::Estimate& e, int digits = 3) {
  return fmt::format("{:.{}f} ({:.{}f}){}", e.mean, digits, e.se, digits, core::Settled(e) ? "" : " *");
}

const bench::LadderRung* HeadingRung(const bench::Ladder& ladder) {
  for (const auto& r : ladder.rungs) {
    if (r.context == std::vector<std::string>{"heading"}) return &r;
  }
  return nullptr;
}

std::string Table(const bench::ExperimentConfig& config, const LadderRequest& request, const bench::Ladder& ladder) {
  const bench::LadderRung* heading = HeadingRung(ladder);
  const bench::Ceiling& first = ladder.rungs.front().ceiling;
  std::string md = fmt::format(
      "# Information ladder: {}\n\n"
      "Config `{}` (seed {}{}), revision {}, mmrl {}. Heading rungs at {} sectors; {} fit and {} test "
      "episodes per rung (the same episodes for every rung: one seed stream); decisions {}; {:.0f} s in all.\n\n"
      "Each rung's laws P_b(o' | o, context, a) are fitted on the fit episodes and scored on the test ones "
      "(`docs/identifiability.md`). Accuracy: the Bayes filter's share of control steps within a period whose "
      "most probable behaviour is the true one (chance {:.3f}); unpinned: on the steps the opponent was not "
      "pinned at a wall. Standard errors in brackets treat episodes as independent; * marks a figure whose "
      "two extrapolations to infinite fit data disagree (not settled: a guess, more fit episodes needed). "
      "Gain: accuracy minus the heading rung's, the test of issue 29 part 5 (>= 0.05 makes a rung a "
      "learning design). The reference rung reads the simulator's truth; no learner may use it.\n\n",
      request.config, request.config, config.seed,
      request.overrides.empty() ? "" : ", " + Joined(request.overrides, " "), bench::BuildRevision(), bench::Version(),
      ladder.heading_sectors, first.fit_episodes, first.test_episodes,
      first.decide_at_changes > 0 ? fmt::format("at state changes (cap {})", first.decide_at_changes)
                                  : std::string("every control step"),
      ladder.seconds, 1.0 / static_cast<double>(first.behaviours.size()));
  md +=
      "| rung | context | values | accuracy | unpinned | gain over heading | MI nats/s | fit steps per "
      "behaviour, context and action | every figure settled |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : ladder.rungs) {
    const core::Identifiability& c = r.ceiling.ceiling;
    const double per_second = c.mutual_information.mean / (c.frames_per_step * r.ceiling.control_period);
    const double per_row =
        static_cast<double>(c.fit_steps) /
        (static_cast<double>(r.ceiling.context_levels) * static_cast<double>(config.spec.camera.Layout().Count()) *
         static_cast<double>(config.spec.Actions().Size()) * static_cast<double>(r.ceiling.behaviours.size()));
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {:.4f} | {:.0f} | {} |\n", r.name, Joined(r.context, " x "),
        r.ceiling.context_levels, WithSe(c.accuracy), WithSe(c.accuracy_unpinned),
        heading ? fmt::format("{:+.3f}", c.accuracy.mean - heading->ceiling.ceiling.accuracy.mean) : std::string("-"),
        per_second, per_row, core::Settled(c) ? "yes" : "no");
  }
  return md;
}

std::string Csv(const bench::Ladder& ladder) {
  const bench::LadderRung* heading = HeadingRung(ladder);
  std::string csv =
      "rung,context,reference,context_levels,accuracy,accuracy_se,accuracy_unpinned,accuracy_unpinned_se,"
      "gain_over_heading,mutual_information_nats_per_step,mutual_information_se,settled\n";
  for (const auto& r : ladder.rungs) {
    const core::Identifiability& c = r.ceiling.ceiling;
    // Without the heading rung (--rungs) there is no gain: an empty field, not a measured 0.
    const std::string gain =
        heading ? fmt::format("{:.6g}", c.accuracy.mean - heading->ceiling.ceiling.accuracy.mean) : std::string();
    csv += fmt::format("\"{}\",{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{}\n", r.name,
                       Joined(r.context, "+"), r.reference ? 1 : 0, r.ceiling.context_levels, c.accuracy.mean,
                       c.accuracy.se, c.accuracy_unpinned.mean, c.accuracy_unpinned.se, gain, c.mutual_information.mean,
                       c.mutual_information.se, core::Settled(c) ? 1 : 0);
  }
  return csv;
}

std::string Json(const bench::ExperimentConfig& config, const LadderRequest& request, const bench::Ladder& ladder) {
  std::string rungs;
  for (const auto& r : ladder.rungs) {
    std::string context;
    for (const auto& n : r.context) context += (context.empty() ? "" : ", ") + reports::JsonString(n);
    rungs += fmt::format(
        "{}{{\"name\": {}, \"context\": [{}], \"reference\": {}, \"context_levels\": {}, "
        "\"ceiling\": {}}}",
        rungs.empty() ? "" : ",\n  ", reports::JsonString(r.name), context, r.reference ? "true" : "false",
        r.ceiling.context_levels, CeilingJson(r.ceiling.ceiling, r.ceiling));
  }
  std::string behaviours;
  for (const auto& n : ladder.rungs.front().ceiling.behaviours)
    behaviours += (behaviours.empty() ? "" : ", ") + reports::JsonString(n);
  return fmt::format(
      "{{\"config\": {}, \"overrides\": {}, \"seed\": {}, \"revision\": {}, \"version\": {}, \"behaviours\": [{}], "
      "\"heading_sectors\": {}, \"fit_episodes\": {}, \"test_episodes\": {}, \"seconds\": {:.3f},\n \"rungs\": [\n  "
      "{}]}}\n",
      reports::JsonString(request.config), reports::JsonString(Joined(request.overrides, " ")), config.seed,
      reports::JsonString(bench::BuildRevision()), reports::JsonString(bench::Version()), behaviours,
      ladder.heading_sectors, ladder.rungs.front().ceiling.fit_episodes, ladder.rungs.front().ceiling.test_episodes,
      ladder.seconds, rungs);
}

}  // namespace

CLI::App* AddLadderCommand(CLI::App& app, LadderRequest& request) {
  std::string rungs;
  for (const auto& r : bench::LadderRungs()) rungs += fmt::format("\n  {} ({}): {}", r.key, r.name, r.doc);
  auto* cmd = app.add_subcommand(
      "ladder",
      "The information ladder: the identifiability ceiling (as `mmrl identifiability` measures it) of each\n"
      "declared opponent-model context, on the same exploration episodes, rung by rung, with each rung's\n"
      "gain in filter accuracy over the heading alone. The rungs (bench/experiment/ladder.cpp):" +
          rungs);
  cmd->add_option("config", request.config, "YAML config file")->required();
  cmd->add_option("overrides", request.overrides, "dotted key=value overrides, e.g. camera.sectors=16");
  cmd->add_option("--fit-episodes", request.fit_episodes,
                  "episodes every rung's laws are fitted on (default 10 x explore.episodes)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--test-episodes", request.test_episodes,
                  "disjoint episodes every rung is scored on (default 2 x explore.episodes)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--heading-sectors", request.heading_sectors,
                  "the heading rungs' sectors (default: the config's camera.heading_sectors, 8 when it is 1)")
      ->check(CLI::Range(2, 64));
  cmd->add_option("--decide-at-changes", request.decide_at_changes,
                  "decisions at state changes, at most this many steps held (0: off; default: the config's)")
      ->check(CLI::Range(0, 250));
  cmd->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  cmd->add_option("--rungs", request.rungs,
                  "the rungs to measure, by key, comma-separated (default: all; e.g. heading,heading-change; "
                  "a rung's gain needs the heading rung among them)")
      ->delimiter(',');
  cmd->add_option("--out,-o", request.out, "folder for ladder.md, ladder.csv, ladder.json and ladder.png");
  cmd->add_flag("--force", request.force, "write into an existing folder that is not an mmrl output folder");
  return cmd;
}

int LadderCommand(const LadderRequest& request) {
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(request.config, request.overrides);
  if (!request.out.empty()) reports::CheckOutputFolder("--out", request.out, request.force);
  bench::CeilingOptions options;
  options.fit_episodes = request.fit_episodes;
  options.test_episodes = request.test_episodes;
  options.heading_sectors = request.heading_sectors;
  options.decide_at_changes = request.decide_at_changes;
  options.threads = request.threads;
  options.progress = bench::StderrIsTerminal();
  bench::CheckLadder(config, options);
  std::vector<bench::RungRow> rows;
  try {
    rows = bench::SelectRungs(request.rungs);
  } catch (const std::invalid_argument& e) {
    throw bench::ConfigError(bench::Printable(e.what()));
  }
  std::uint64_t need = 0;
  for (const auto& o : bench::LadderOptions(config, options, rows))
    need = std::max(need, bench::CeilingMemory(config, o));
  const std::uint64_t have = bench::MachineResources().memory_bytes;
  if (have > 0 && static_cast<double>(need) > 0.8 * static_cast<double>(have)) {
    throw bench::ConfigError(
        fmt::format("--test-episodes, --fit-episodes, camera.sectors, camera.ring_edges: the ladder's largest rung "
                    "would hold about {:.1f} GB, more than 80% of this machine's {:.1f} GB",
                    static_cast<double>(need) / 1e9, static_cast<double>(have) / 1e9));
  }
  const bench::Ladder ladder = bench::MeasureLadder(
      config, options,
      [](const bench::LadderRung& r, int i, int n) {
        fmt::print(stderr, "ladder: rung {}/{} {}: accuracy {:.3f} ({:.1f} s)\n", i + 1, n, r.name,
                   r.ceiling.ceiling.accuracy.mean, r.ceiling.seconds);
      },
      rows);
  const std::string md = Table(config, request, ladder);
  fmt::print("{}", md);
  if (request.out.empty()) return 0;
  reports::OutputFolder folder(request.out, "the information ladder");
  const fs::path dir(request.out);
  reports::WriteFileAtomically((dir / "ladder.md").string(), md);
  reports::WriteFileAtomically((dir / "ladder.csv").string(), Csv(ladder));
  reports::WriteFileAtomically((dir / "ladder.json").string(), Json(config, request, ladder));
  const reports::ProgramResult plot =
      reports::RunProgram({"/usr/bin/python3", std::string(MMRL_SOURCE_DIR) + "/reports/plot_ladder.py", request.out});
  folder.Done();
  if (plot.exit_code != 0) fmt::print(stderr, "warning: no figure: {}\n", plot.output);
  fmt::print("written: {}/ladder.md, ladder.csv, ladder.json{}\n", request.out,
             plot.exit_code == 0 ? ", ladder.png" : "");
  return 0;
}

}  // namespace mmrl::app
