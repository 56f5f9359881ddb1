#include "app/scaling_command.h"

#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "app/cluster.h"
#include "app/declared_plan.h"
#include "app/record_store.h"
#include "app/record_wire.h"
#include "bench/config/config_error.h"
#include "bench/experiment/agent_registry.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/scaling_model.h"
#include "bench/experiment/stages.h"
#include "bench/experiment/sweep_spec.h"
#include "bench/experiment/unit_queue.h"
#include "bench/store/result_store.h"
#include "reports/atomic_file.h"
#include "reports/output_folder.h"
#include "reports/subprocess.h"

namespace mmrl::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

template <class F>
double Time(int n, F f) {
  const auto t = Clock::now();
  for (int i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double>(Clock::now() - t).count() / n;
}

// A hand-out from rank 0's queue: 100 systems of 100 units over 64 ranks, every unit handed out.
double NextCost() {
  std::vector<bench::QueuedUnit> units;
  for (int s = 0; s < 100; ++s) {
    units.push_back({true, -1});
    for (int i = 0; i < 99; ++i) units.push_back({false, s});
  }
  bench::UnitQueue queue(units, std::vector<bool>(units.size(), true), 64);
  const auto t = Clock::now();
  long n = 0;
  while (queue.Next(static_cast<int>(n % 64))) ++n;
  return std::chrono::duration<double>(Clock::now() - t).count() / static_cast<double>(n);
}

std::string DumpValue(const std::string& dump, const std::string& key) {
  std::istringstream in(dump);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  }
  return "";
}

// Rank 0's request costs, measured on a scratch store beside nothing of the user's: writing a unit
// like `sample` inside a batch and committing a batch (GroupCommit), reading it back, a hand-out
// from a queue, and an exploration of `blob` bytes.
bench::ServerCosts MeasureServer(const records::AgentRecord& sample, const std::string& blob) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("mmrl_scaling_{}", getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  bench::ServerCosts c;
  {
    bench::ResultStore store =
        bench::ResultStore::Open((dir / "scratch.db").string(), {"scratch", "", "x: 1\n", 1, "", "r", 1});
    LocalRecords records(store, {1 << 30, 1e9});  // one batch, committed when asked: writes without a sync
    for (int p = 0; p < 2; ++p) store.WritePoint({p, std::to_string(p), {}});
    records::AgentRecord one = sample;
    one.trials.resize(1);
    const int n = 40;
    const double full = Time(n, [&](int i) { records.SaveAgent(0, i, 0, sample); });
    const double single = Time(n, [&](int i) { records.SaveAgent(1, i, 0, one); });
    const double t = static_cast<double>(sample.trials.size());
    c.write_trial = t > 1 ? std::max(0.0, (full - single) / (t - 1)) : 0;
    c.write_unit = std::max(0.0, single - c.write_trial);
    const double committed = Time(20, [&](int i) {
      records.SaveAgent(1, 1000 + i, 0, one);
      records.Tick(true);
    });
    c.commit = std::max(0.0, committed - single);
    LocalRecords plain(store);  // a write per transaction, as one process writes
    c.alone = Time(n, [&](int i) { plain.SaveAgent(1, 2000 + i, 0, one); });
    c.batch_units = kGroupCommit.units;
    c.batch_seconds = kGroupCommit.seconds;
    const double hit = Time(n, [&](int i) { records.LoadAgent(0, i, sample.name, false, static_cast<int>(t)); });
    c.read_trial = t > 0 ? hit / t : 0;
    c.read_unit = 0;
    c.next = NextCost();
    records.Tick(true);
    if (!blob.empty()) {
      const double w = Time(5, [&](int i) { records.SaveBlob(i, "blob", blob); });
      const double r = Time(5, [&](int i) { records.LoadBlob(i, "blob"); });
      c.blob_byte = (w + r) / 2 / static_cast<double>(blob.size());
    }
  }
  fs::remove_all(dir);
  c.bytes_per_trial = sample.trials.empty() ? 71
                                            : static_cast<double>(wire::Writer().Agent(sample).Bytes().size()) /
                                                  static_cast<double>(sample.trials.size());
  return c;
}

// The model's cost grows with units + ranks (measured: 2.4 s for 10,140 units at 2048 ranks,
// with the searches for the 90% and 75% counts); a rank count and the number of counts are
// still bounded, so that a whole command stays within about half a minute.
constexpr int kMaxRanks = 2048;
constexpr std::size_t kMaxRankCounts = 16;

std::vector<int> ParseRanks(const std::string& text, const std::string& option = "--ranks") {
  const auto refuse = [&](const std::string& why) {
    return bench::ConfigError(option + " '" + bench::Printable(text) + "': " + why);
  };
  std::vector<int> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 7 ||
        std::stoi(item) < 1 || std::stoi(item) > kMaxRanks) {
      throw refuse(fmt::format("expected rank counts from 1 to {} separated by commas, e.g. 1,2,8,64", kMaxRanks));
    }
    if (std::find(out.begin(), out.end(), std::stoi(item)) != out.end()) throw refuse(item + " is given twice");
    out.push_back(std::stoi(item));
  }
  if (out.empty() || text.back() == ',') throw refuse("expected rank counts, e.g. 1,2,8,64");
  if (out.size() > kMaxRankCounts) throw refuse(fmt::format("{} rank counts; at most {}", out.size(), kMaxRankCounts));
  return out;
}

}  // namespace

CLI::App* AddScalingCommand(CLI::App& app, ScalingRequest& request) {
  auto* c = app.add_subcommand(
      "scaling",
      "Predict a stored sweep's wall time on R MPI ranks: replays the unit costs its run recorded through\n"
      "the ranks' scheduler (a discrete-event model of rank 0's queue, its single server and the network),\n"
      "with rank 0's request costs measured now; prints wall, efficiency and what limits it, and writes\n"
      "scaling.md, scaling.csv and scaling.png (efficiency against ranks) into --out");
  c->add_option("db", request.db, "results store of a finished sweep")->required();
  c->add_option("--run", request.run, "which run of the store (needed when it holds several)");
  c->add_option(
       "--ranks", request.ranks,
       fmt::format("rank counts to predict: at most {}, each from 1 to {} (the model's cost grows with units + "
                   "ranks: about 2.5 s for 10,000 units at 2048)",
                   kMaxRankCounts, kMaxRanks))
      ->capture_default_str();
  c->add_option("--latency-us", request.latency_us,
                "network latency one way, microseconds (an assumption), at most 1e6 (one second)")
      ->capture_default_str()
      ->check(NonNegativeNumber())
      ->check(CLI::Range(0.0, 1e6).description(""));
  c->add_option("--bandwidth-gbs", request.bandwidth_gbs, "network bandwidth, GB/s (an assumption), 1e-6 to 1e6")
      ->capture_default_str()
      ->check(PositiveNumber())
      ->check(CLI::Range(1e-6, 1e6).description(""));
  c->add_option("--measured", request.measured,
                "measured walls to set beside the predictions, R=SECONDS (e.g. 1=58.1 2=61.0)");
  c->add_option("--out,-o", request.out, "folder for scaling.md, scaling.csv, scaling.png");
  c->add_option("--sweep", request.sweep,
                "model the declared sweep FILE instead of the store's own (e.g. configs/sweep_large.yaml): its units, "
                "each costed at the store's mean for its stage and agent (an agent the store never ran: the mean of "
                "its evaluations)")
      ->check(CLI::ExistingFile);
  return c;
}

namespace {

// --measured R=SECONDS pairs, each R one of `ranks`.
std::map<int, double> ParseMeasured(const ScalingRequest& request, const std::vector<int>& ranks) {
  std::map<int, double> measured;
  for (const auto& m : request.measured) {
    const std::size_t eq = m.find('=');
    const std::vector<int> r = eq == std::string::npos ? std::vector<int>{} : ParseRanks(m.substr(0, eq), "--measured");
    std::size_t used = 0;
    double seconds = -1;
    try {
      seconds = std::stod(m.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (r.size() != 1 || used != m.size() - eq - 1 || !(seconds > 0) || !std::isfinite(seconds)) {
      throw bench::ConfigError("--measured '" + bench::Printable(m) +
                               "': expected RANKS=SECONDS with RANKS >= 1 and SECONDS > 0, e.g. 2=61.0");
    }
    if (std::find(ranks.begin(), ranks.end(), r[0]) == ranks.end()) {
      throw bench::ConfigError("--measured '" + bench::Printable(m) + "': " + std::to_string(r[0]) +
                               " ranks is not in --ranks " + request.ranks);
    }
    if (measured.count(r[0])) {
      throw bench::ConfigError(fmt::format("--measured '{}': {} ranks was measured already ({:g} s): give each once",
                                           bench::Printable(m), r[0], measured.at(r[0])));
    }
    measured[r[0]] = seconds;
  }
  return measured;
}

// The agents of `shape` that replay the gate's runs, and their source.
void Replaying(bench::SweepShape& shape) {
  shape.source = bench::GateRunsSource().name;
  for (const auto& a : shape.agents) {
    const bench::AgentEntry* e = bench::FindAgent(a);
    if (e && e->needs_gate_runs) shape.replaying.push_back(a);
  }
}

// The declared sweep `path`'s units, each costed at the mean `measured` recorded for its stage and
// agent (an agent it never ran: the mean over its evaluations), with every trial the config asks.
std::vector<bench::ModelUnit> DeclaredUnits(const std::string& path, const std::vector<bench::ModelUnit>& measured,
                                            bench::SweepShape& shape) {
  const bench::SweepSpec spec = bench::LoadSweep(path, {});
  std::vector<bench::SweepPointConfig> points;
  for (const auto& p : bench::Expand(spec))
    points.push_back({p.index, p.id, p.overrides, bench::LoadExperimentConfig(spec.base_path, p.overrides)});
  std::map<std::pair<int, std::string>, std::pair<double, int>> cost;  // (stage, agent) -> (sum, n)
  for (const auto& u : measured) {
    for (const std::string& agent : {u.agent, std::string("*")}) {
      if (u.stage != bench::Stage::kEvaluate && agent == "*") continue;
      auto& c = cost[{static_cast<int>(u.stage), agent}];
      c.first += u.seconds;
      ++c.second;
    }
  }
  auto mean = [&](bench::Stage stage, const std::string& agent) {
    auto it = cost.find({static_cast<int>(stage), agent});
    if (it == cost.end() && stage == bench::Stage::kEvaluate) it = cost.find({static_cast<int>(stage), "*"});
    if (it == cost.end())
      throw bench::StoreError("scaling --sweep: the store recorded no unit of that kind to cost it");
    return it->second.first / it->second.second;
  };
  std::vector<bench::ModelUnit> units;
  for (const bench::PlannedUnit& u : bench::PlanUnits(points)) {
    const bench::SweepPointConfig& first = points[static_cast<std::size_t>(u.points.front())];
    units.push_back({u.key.stage, u.key.learn_seed, first.index, u.key.agent,
                     u.key.stage == bench::Stage::kExplore ? "" : fmt::format("{:016x}", u.key.learn_key),
                     u.key.adaptive, mean(u.key.stage, u.key.agent),
                     u.key.stage == bench::Stage::kEvaluate ? first.config.eval.trials : 0L, 0});
  }
  const bench::ExperimentConfig& base = points.front().config;
  shape = {static_cast<int>(points.size()), base.learn.seeds, {}, ""};
  if (base.eval.adaptive.enabled) shape.baseline = base.eval.adaptive.baseline;
  for (const std::size_t i : bench::EvaluationOrder(base)) shape.agents.push_back(base.eval.agents[i]);
  Replaying(shape);
  return units;
}

// The first learning seed's stored exploration (fitted + held-out blobs): what rank 0 ships.
std::string ExplorationBlob(const bench::ResultStore& store, const std::vector<bench::UnitRow>& rows, int seeds) {
  std::string blob;
  for (int k = 0; k < seeds && blob.empty(); ++k) {
    for (const auto& r : rows) {
      if (r.kind != "explore" || r.learn_seed != k) continue;
      const std::string key = r.unit.substr(r.unit.rfind(' ') + 1);
      const auto fitted = store.ReadModel(-1, k, "experience " + key + " fitted");
      const auto heldout = store.ReadModel(-1, k, "experience " + key + " held-out");
      if (fitted && heldout) blob = *fitted + *heldout;
      break;
    }
  }
  return blob;
}

// The predictions beside the measured walls: printed, and with --out written as scaling.md,
// scaling.csv and scaling.png.
void WriteScaling(const ScalingRequest& request, const bench::ResultStore& store,
                  const std::vector<bench::ModelUnit>& units, const bench::ServerCosts& costs,
                  const std::vector<bench::ScalingPoint>& predicted, const std::map<int, double>& measured,
                  const std::string& room) {
  const auto info = store.ReadRunInfo();
  const std::string threads = info.count("threads_per_rank") ? info.at("threads_per_rank") : "?";
  const std::string recorded = info.count("ranks") ? info.at("ranks") : "?";
  double work = 0;
  for (const auto& u : units) work += u.seconds;
  std::string md = fmt::format(
      "# Scaling model: run '{}' ({}, base seed {}, revision `{}`; store {})\n\n"
      "Replays the {} unit costs the run recorded ({} ranks x {} threads; {:.1f} s of work: explorations, learned "
      "systems, "
      "evaluations) through the ranks' scheduler (rank 0's queue). Every rank has {} threads. Rank 0's request costs, "
      "measured now on a scratch store: write {:.3f} ms per unit + {:.2f} us per trial inside a batch, commit {:.2f} "
      "ms per batch (of up to {} writes or {:g} s), {:.2f} ms a write on its own (1 rank), hand-out {:.2f} us, "
      "exploration {:.1f} MB at {:.2f} ms per MB; "
      "{:.0f} bytes per trial on the wire. Assumed network: {:g} us latency one way, {:g} GB/s.\n\n"
      "| ranks | predicted wall s | efficiency | rank 0 server busy | work / ranks s | critical path s | systems "
      "learned | requests | writes | commits | bound by | measured wall s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      store.Identity().name, store.Identity().config_path, store.Identity().base_seed, store.Identity().revision,
      request.db, units.size(), recorded, threads, work, threads, costs.write_unit * 1e3, costs.write_trial * 1e6,
      costs.commit * 1e3, costs.batch_units, costs.batch_seconds, costs.alone * 1e3, costs.next * 1e6,
      costs.blob_bytes / 1e6, costs.blob_byte * 1e9, costs.bytes_per_trial, request.latency_us, request.bandwidth_gbs);
  if (!request.sweep.empty()) {  // the units are the declared sweep's, not the run's
    md.insert(
        md.find("\n\n") + 2,
        fmt::format("**The declared sweep `{}`**: its {} units, each costed at the mean this run recorded for its "
                    "stage and agent ({:.1f} s of work in all). The run's own units are not replayed.\n\n",
                    request.sweep, units.size(), work));
  }
  std::string csv =
      "ranks,predicted_wall_s,efficiency,server_busy,work_bound_s,critical_path_s,learned,requests,writes,commits,"
      "limit,"
      "measured_wall_s\n";
  fmt::print("{:>6} {:>10} {:>10} {:>8} {:>10} {:>10} {:>8} {:>9}  {}\n", "ranks", "wall s", "efficiency", "server",
             "work/R s", "crit. s", "learned", "requests", "bound by");
  for (const auto& p : predicted) {
    const auto m = measured.find(p.ranks);
    const std::string ms = m == measured.end() ? "" : fmt::format("{:.1f}", m->second);
    fmt::print("{:>6} {:>10.2f} {:>9.1f}% {:>7.1f}% {:>10.2f} {:>10.2f} {:>8} {:>9}  {}{}\n", p.ranks, p.wall,
               100 * p.efficiency, 100 * p.server_busy, p.work_bound, p.critical_path, p.learned, p.requests, p.limit,
               ms.empty() ? "" : "  (measured " + ms + " s)");
    md += fmt::format("| {} | {:.2f} | {:.1f}% | {:.1f}% | {:.2f} | {:.2f} | {} | {} | {} | {} | {} | {} |\n", p.ranks,
                      p.wall, 100 * p.efficiency, 100 * p.server_busy, p.work_bound, p.critical_path, p.learned,
                      p.requests, p.writes, p.commits, p.limit, ms.empty() ? "-" : ms);
    csv += fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{},{}\n", p.ranks, p.wall, p.efficiency,
                       p.server_busy, p.work_bound, p.critical_path, p.learned, p.requests, p.writes, p.commits,
                       p.limit, ms);
  }
  // What rank 0 counted when the run itself ran on ranks, beside the model's count at that size.
  if (info.count("mpi_requests") && info.count("mpi_writes") && info.count("mpi_commits")) {
    const auto at = std::find_if(predicted.begin(), predicted.end(),
                                 [&](const bench::ScalingPoint& p) { return std::to_string(p.ranks) == recorded; });
    const std::string line = fmt::format(
        "The run itself, on {} ranks, counted on rank 0: {} requests, {} writes, {} commits{}.", recorded,
        info.at("mpi_requests"), info.at("mpi_writes"), info.at("mpi_commits"),
        at == predicted.end()
            ? ""
            : fmt::format(" (the model at {} ranks: {}, {}, {})", at->ranks, at->requests, at->writes, at->commits));
    fmt::print("{}\n", line);
    md += "\n" + line + "\n";
  }
  md += "\n" + room + "\n";
  fmt::print("{}\n", room);
  if (!request.out.empty()) {
    reports::OutputFolder folder(request.out, "the scaling report");
    reports::WriteFileAtomically((fs::path(request.out) / "scaling.md").string(), md);
    reports::WriteFileAtomically((fs::path(request.out) / "scaling.csv").string(), csv);
    const reports::ProgramResult plot = reports::RunProgram(
        {"/usr/bin/python3", std::string(MMRL_SOURCE_DIR) + "/reports/plot_scaling.py", request.out});
    folder.Done();
    if (plot.exit_code != 0) fmt::print(stderr, "warning: no figure: {}\n", plot.output);
    fmt::print("written: {}/scaling.md, scaling.csv{}\n", request.out, plot.exit_code == 0 ? ", scaling.png" : "");
  }
}

}  // namespace

int ScalingCommand(const ScalingRequest& request) {
  const std::vector<int> ranks = ParseRanks(request.ranks);
  if (!request.out.empty()) reports::CheckOutputFolder("-o", request.out);
  const std::map<int, double> measured = ParseMeasured(request, ranks);
  bench::ResultStore store = bench::ResultStore::OpenExisting(request.db, request.run);
  const std::vector<bench::UnitRow> rows = store.ReadUnits();
  const auto info = store.ReadRunInfo();
  if (rows.empty() && info.count("shard")) {
    throw bench::StoreError(request.db + ": run '" + store.Identity().name + "' is shard " + info.at("shard") +
                            " and ran no unit (its shard of the sweep was empty): model the merged store");
  }
  if (rows.empty()) {
    throw bench::StoreError(
        request.db + ": run '" + store.Identity().name +
        "' recorded no unit costs (table units): it was stored before mmrl recorded them; run the sweep again");
  }
  if (const std::string missing = Unfinished(store); !missing.empty()) {
    fmt::print(stderr,
               "warning: {}: run '{}' is unfinished ({}): the model replays only the units it ran, so its walls are "
               "those of the part stored\n",
               request.db, store.Identity().name, bench::Printable(missing));
  }
  std::vector<bench::ModelUnit> units;
  int seeds = 0;
  const records::AgentRecord* sample = nullptr;
  for (const auto& r : rows) {
    const bench::Stage stage = r.kind == "explore" ? bench::Stage::kExplore
                               : r.kind == "learn" ? bench::Stage::kLearn
                                                   : bench::Stage::kEvaluate;
    units.push_back({stage, r.learn_seed, r.point, r.agent, r.learn_key, r.adaptive, r.seconds, r.trials, 0});
    seeds = std::max(seeds, r.learn_seed + 1);
  }
  std::map<std::tuple<int, int, std::string>, int> traced;  // an evaluation's traced trials, at its first point
  for (const auto& t : store.TracedTrials()) traced[{t.point, t.learn_seed, t.agent}] = t.done;
  for (auto& u : units) {
    if (const auto it = traced.find({u.point, u.learn_seed, u.agent});
        u.stage == bench::Stage::kEvaluate && it != traced.end())
      u.traces = it->second;
  }
  const records::RunRecord point0 = store.ReadPoint(0);
  bench::SweepShape shape;
  shape.points = static_cast<int>(store.Points().size());
  shape.seeds = seeds;
  const std::string& dump = store.Identity().config_dump;
  if (DumpValue(dump, "eval.adaptive.enabled") == "true") shape.baseline = DumpValue(dump, "eval.adaptive.baseline");
  const std::vector<std::string> names = point0.AgentNames();
  for (const std::size_t i : bench::EvaluationOrder(names, shape.baseline)) shape.agents.push_back(names[i]);
  Replaying(shape);
  for (const auto& ls : point0.learn_seeds) {
    for (const auto& a : ls.agents) {
      if (!sample || a.trials.size() > sample->trials.size()) sample = &a;
    }
  }
  const std::string blob = ExplorationBlob(store, rows, seeds);
  if (!request.sweep.empty()) units = DeclaredUnits(request.sweep, units, shape);
  bench::ServerCosts costs = MeasureServer(sample ? *sample : records::AgentRecord{}, blob);
  costs.latency = request.latency_us * 1e-6;
  costs.bandwidth = request.bandwidth_gbs * 1e9;
  costs.blob_bytes = static_cast<double>(blob.size());
  const std::vector<bench::ScalingPoint> predicted = bench::PredictScaling(units, shape, costs, ranks);
  // How many ranks the sweep can keep busy: said plainly, so that nobody books a cluster it cannot use.
  const int at90 = bench::MostRanksAt(units, shape, costs, 0.90, kMaxRanks);
  const int at75 = bench::MostRanksAt(units, shape, costs, 0.75, kMaxRanks);
  const int asked = *std::max_element(ranks.begin(), ranks.end());
  std::string room = fmt::format("This sweep keeps at most {} ranks busy at 90% efficiency and {} at 75% ({} units).",
                                 at90, at75, units.size());
  const auto most = std::max_element(predicted.begin(), predicted.end(),
                                     [](const auto& a, const auto& b) { return a.ranks < b.ranks; });
  if (asked > at75 && most->limit == "server") {
    room +=
        fmt::format(" At {} ranks rank 0's store binds it (busy {:.0f}% of the wall): more ranks would wait on rank 0.",
                    asked, 100 * most->server_busy);
  } else if (asked > at75) {
    room +=
        fmt::format(" It is too small for {} ranks: more ranks would wait ({}); give it more learning seeds or points.",
                    asked, most->limit);
  }
  WriteScaling(request, store, units, costs, predicted, measured, room);
  return 0;
}

}  // namespace mmrl::app
