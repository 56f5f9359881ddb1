#include "app/store_sink.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "app/run_record.h"
#include "bench/experiment/provenance.h"

namespace mmrl::app {

StoreSink::StoreSink(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points)
    : store_(store), points_(points) {
  for (const auto& p : points_) {
    store_.WritePoint({p.index, p.id, p.overrides});
    bench::ExperimentResult skeleton;
    skeleton.config = p.config;
    skeleton.config_dump = bench::CanonicalDump(p.config);
    skeleton.config_hash = bench::HashText(skeleton.config_dump);
    skeleton.revision = bench::BuildRevision();
    const core::ModuleMap map = bench::ModuleAssignment(p.config);
    skeleton.modules = map.Names();
    skeleton.module_of_behaviour = map.OfBehaviour();
    store_.WritePointSetup(p.index, ToRecord(skeleton));
  }
}

const bench::SweepPointConfig& StoreSink::Point(int index) const {
  for (const auto& p : points_) {
    if (p.index == index) return p;
  }
  throw std::invalid_argument("StoreSink: no sweep point " + std::to_string(index));
}

std::optional<bench::AgentRun> StoreSink::LoadRun(int point, int learn_seed, const std::string& agent) {
  const bench::ExperimentConfig& config = Point(point).config;
  // Complete: all eval.trials, or an adaptive unit with the trials its stop row names.
  const bool adaptive = bench::Adaptive(config, agent);
  const std::optional<reports::StopRecord> stop = adaptive ? store_.ReadStop(point, learn_seed, agent) : std::nullopt;
  if (adaptive && !stop) return std::nullopt;
  const int needed = stop ? stop->trials : config.eval.trials;
  if (store_.TrialsDone(point, learn_seed, agent) < needed) return std::nullopt;
  reports::AgentRecord a;
  a.name = agent;
  a.trials = store_.ReadTrials(point, learn_seed, agent);
  a.trials.resize(static_cast<std::size_t>(needed));
  a.diagnostics = store_.ReadDiagnostics(point, learn_seed, agent);
  a.stop = stop;
  return FromRecord(a);
}

void StoreSink::SaveRun(int point, int learn_seed, const bench::AgentRun& run, const bench::SeedPlan&) {
  const bench::ExperimentConfig& config = Point(point).config;
  const auto& agents = config.eval.agents;
  const int index = static_cast<int>(std::find(agents.begin(), agents.end(), run.name) - agents.begin());
  reports::AgentRecord record = ToRecord(run, config, learn_seed);
  std::vector<reports::TrialRecord> trials = std::move(record.trials);
  record.trials.clear();
  store_.WriteAgent(point, learn_seed, index, record);
  if (record.diagnostics) store_.WriteDiagnostics(point, learn_seed, run.name, *record.diagnostics);
  if (record.stop) store_.WriteStop(point, learn_seed, run.name, *record.stop);
  store_.WriteTrials(point, learn_seed, run.name, 0, trials);  // last, in one transaction: complete trials mean a complete unit
}

std::optional<bench::LearnSeedResult> StoreSink::LoadSeed(int point, int learn_seed) {
  auto it = stored_.find(point);
  if (it == stored_.end()) it = stored_.emplace(point, store_.ReadPoint(point)).first;
  for (const auto& s : it->second.learn_seeds) {
    if (s.index != learn_seed) continue;
    if (s.plans.empty()) return std::nullopt;  // written by an older store, or cut short: store it again
    return FromRecord(s);
  }
  return std::nullopt;
}

void StoreSink::SaveSeed(int point, const bench::LearnSeedResult& seed) {
  const reports::LearnSeedRecord record = ToRecord(seed, Point(point).config, false);
  store_.WritePlans(point, seed.index, record.plans);  // first: a learn-seed row means its plans are stored
  store_.WriteLearnSeed(point, record);
}

void StoreSink::SaveTrace(int point, int learn_seed, const std::string& agent, int trial, const sim::TrialResult& traced) {
  const bench::ExperimentConfig& config = Point(point).config;
  const auto& agents = config.eval.agents;
  bench::AgentRun bare;
  bare.name = agent;
  reports::AgentRecord record = ToRecord(bare, config, learn_seed);
  // Recorded before the unit's trials (WriteAgent again later is a replace), so traces of a unit cut
  // short are written again when it is rerun.
  store_.WriteAgent(point, learn_seed, static_cast<int>(std::find(agents.begin(), agents.end(), agent) - agents.begin()),
                    record);
  store_.WriteTrace(point, learn_seed, agent, trial, ToTraceRows(traced));
}

// Blobs belong to the whole sweep, not to a point: point -1 in the models table.
std::optional<std::string> StoreSink::LoadBlob(int learn_seed, const std::string& key) {
  return store_.ReadModel(-1, learn_seed, key);
}

void StoreSink::SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) {
  store_.WriteModel(-1, learn_seed, key, bytes);
}

bench::RunIdentity SweepIdentity(const std::string& name, const std::string& base_path,
                                 const bench::ExperimentConfig& base, const std::vector<bench::SweepPointConfig>& points,
                                 const std::string& sweep_text) {
  bench::RunIdentity id;
  id.name = name;
  id.config_path = base_path;
  id.revision = bench::BuildRevision();
  id.base_seed = base.seed;
  if (sweep_text.empty() || points.empty()) {
    id.config_dump = bench::CanonicalDump(points.empty() ? base : points.front().config);
  } else {
    // The settings every point shares (so a changed one is named key by key on resume), and the
    // values of those that vary, axis by axis.
    std::vector<std::vector<std::string>> dumps;
    for (const auto& p : points) {
      std::vector<std::string> lines;
      std::istringstream in(bench::CanonicalDump(p.config));
      for (std::string line; std::getline(in, line);) lines.push_back(line);
      dumps.push_back(std::move(lines));
    }
    id.sweep_text = sweep_text + "\n";
    for (std::size_t l = 0; l < dumps.front().size(); ++l) {
      bool shared = true;
      for (const auto& d : dumps) shared = shared && l < d.size() && d[l] == dumps.front()[l];
      if (shared) {
        id.config_dump += dumps.front()[l] + "\n";
        continue;
      }
      const std::string key = dumps.front()[l].substr(0, dumps.front()[l].find(':'));
      std::string values;
      for (const auto& d : dumps) {
        const std::string v = l < d.size() ? d[l].substr(d[l].find(':') + 2) : "";
        if (values.find(" " + v + ",") == std::string::npos) values += " " + v + ",";
      }
      id.sweep_text += key + ":" + values.substr(0, values.size() - 1) + "\n";
    }
  }
  id.config_hash = bench::HashText(id.config_dump);
  return id;
}

}  // namespace mmrl::app
