#include "app/store_sink.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "app/run_record.h"
#include "bench/experiment/provenance.h"

namespace mmrl::app {

void WritePointSetups(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points) {
  store.WriteRunInfo("points", std::to_string(points.size()));  // what the run declares, before any point
  for (const auto& p : points) {
    store.WritePoint({p.index, p.id, p.overrides});
    bench::ExperimentResult skeleton;
    skeleton.config = p.config;
    skeleton.config_dump = bench::CanonicalDump(p.config);
    skeleton.config_hash = bench::HashText(skeleton.config_dump);
    skeleton.revision = bench::BuildRevision();
    const core::ModuleMap map = bench::ModuleAssignment(p.config);
    skeleton.modules = map.Names();
    skeleton.module_of_behaviour = map.OfBehaviour();
    store.WritePointSetup(p.index, ToRecord(skeleton));
  }
}

StoreSink::StoreSink(bench::ResultStore& store, const std::vector<bench::SweepPointConfig>& points,
                     const bench::ShardShare* shard)
    : owned_(std::make_unique<LocalRecords>(store)), records_(owned_.get()), points_(points), shard_(shard) {
  WritePointSetups(store, points);
}

StoreSink::StoreSink(RecordStore& records, const std::vector<bench::SweepPointConfig>& points,
                     const bench::ShardShare* shard)
    : records_(&records), points_(points), shard_(shard) {}

const bench::SweepPointConfig& StoreSink::Point(int index) const {
  for (const auto& p : points_) {
    if (p.index == index) return p;
  }
  throw std::invalid_argument("StoreSink: no sweep point " + std::to_string(index));
}

int StoreSink::AgentIndex(int point, const std::string& agent) const {
  const auto& agents = Point(point).config.eval.agents;
  return static_cast<int>(std::find(agents.begin(), agents.end(), agent) - agents.begin());
}

std::optional<bench::AgentRun> StoreSink::LoadRun(int point, int learn_seed, const std::string& agent) {
  const bench::ExperimentConfig& config = Point(point).config;
  // Complete: all eval.trials, or an adaptive unit with the trials its stop row names.
  const auto a = records_->LoadAgent(point, learn_seed, agent, bench::Adaptive(config, agent), config.eval.trials);
  if (!a) return std::nullopt;
  return FromRecord(*a);
}

std::optional<bench::AgentRun> StoreSink::AwaitRun(int point, int learn_seed, const std::string& agent) {
  const bench::ExperimentConfig& config = Point(point).config;
  const auto a = records_->AwaitAgent(point, learn_seed, agent, bench::Adaptive(config, agent), config.eval.trials);
  if (!a) return std::nullopt;
  return FromRecord(*a);
}

void StoreSink::SaveRun(int point, int learn_seed, const bench::AgentRun& run, const bench::SeedPlan&) {
  records_->SaveAgent(point, learn_seed, AgentIndex(point, run.name), ToRecord(run, Point(point).config, learn_seed));
}

std::optional<bench::LearnSeedResult> StoreSink::LoadSeed(int point, int learn_seed) {
  const auto s = records_->LoadLearnSeed(point, learn_seed);
  if (!s) return std::nullopt;
  return FromRecord(*s);
}

void StoreSink::SaveSeed(int point, const bench::LearnSeedResult& seed) {
  records_->SaveLearnSeed(point, ToRecord(seed, Point(point).config, false));
}

void StoreSink::SaveTrace(int point, int learn_seed, const std::string& agent, int trial,
                          const sim::TrialResult& traced) {
  bench::AgentRun bare;
  bare.name = agent;
  records_->SaveTrace(point, learn_seed, AgentIndex(point, agent), ToRecord(bare, Point(point).config, learn_seed),
                      trial, ToTraceRows(traced));
}

std::optional<std::string> StoreSink::LoadBlob(int learn_seed, const std::string& key) {
  return records_->LoadBlob(learn_seed, key);
}

std::optional<std::string> StoreSink::AwaitBlob(int learn_seed, const std::string& key) {
  return records_->AwaitBlob(learn_seed, key);
}

void StoreSink::SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) {
  records_->SaveBlob(learn_seed, key, bytes);
}

bool StoreSink::Claim(const bench::UnitKey& unit) { return shard_ == nullptr || shard_->Owns(unit); }

std::optional<bench::HandedUnit> StoreSink::NextUnit() { return records_->NextUnit(records_->Rank()); }

void StoreSink::RecordUnit(const bench::UnitCost& cost) {
  const char* kind = cost.unit.stage == bench::Stage::kExplore ? "explore"
                     : cost.unit.stage == bench::Stage::kLearn ? "learn"
                                                               : "evaluate";
  records_->SaveUnit({cost.unit.Text(), kind, cost.unit.learn_seed, cost.point, cost.unit.agent,
                      cost.unit.stage == bench::Stage::kExplore ? "" : fmt::format("{:016x}", cost.unit.learn_key),
                      cost.unit.adaptive, cost.seconds, cost.trials, records_->Rank()});
}

bench::StoreOptions RunStoreOptions(bool allow_revision_change) {
  bench::StoreOptions options;
  options.allow_revision_change = allow_revision_change;
  options.default_dump =
      bench::CanonicalDump(bench::ExperimentConfig{});  // settings added since keep their old meaning
  options.retired = bench::ExperimentConfig::Retired();
  return options;
}

bench::RunIdentity SweepIdentity(const std::string& name, const std::string& base_path,
                                 const bench::ExperimentConfig& base,
                                 const std::vector<bench::SweepPointConfig>& points, const std::string& sweep_text) {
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
