#include "app/run_record.h"

#include <stdexcept>

#include "bench/experiment/agent_registry.h"

namespace mmrl::app {
namespace {

records::TrialRecord ToRecord(const sim::TrialResult& t, std::uint64_t seed) {
  return {seed,
          sim::OutcomeName(t.outcome),
          t.Success(),
          t.steps,
          t.collided,
          t.final_ball_distance,
          t.final_opponent_distance};
}

sim::Outcome OutcomeNamed(const std::string& name) {
  for (const sim::Outcome o : sim::kOutcomes) {
    if (name == sim::OutcomeName(o)) return o;
  }
  throw std::invalid_argument("unknown trial outcome '" + name + "' in stored results");
}

}  // namespace

records::AgentRecord ToRecord(const bench::AgentRun& run, const bench::ExperimentConfig& config, int learn_seed) {
  const bench::AgentEntry* entry = bench::FindAgent(run.name);
  records::AgentRecord a;
  a.name = run.name;
  a.seconds = run.seconds;
  if (entry) {
    a.description = entry->description;
    a.group = entry->group;
    a.gated = entry->reads_gate;
    a.paper = entry->paper;
  }
  const bench::SeedPlan seeds = bench::EvaluationSeeds(config, learn_seed);
  for (std::size_t i = 0; i < run.trials.size(); ++i) a.trials.push_back(ToRecord(run.trials[i], seeds.Seed(i)));
  a.diagnostics = run.diagnostics;
  a.stop = run.stop;
  return a;
}

records::LearnSeedRecord ToRecord(const bench::LearnSeedResult& seed, const bench::ExperimentConfig& config,
                                  bool with_agents) {
  records::LearnSeedRecord rec = seed;  // the record part as it is; its agents from the runs
  rec.agents.clear();
  if (with_agents) {
    for (const auto& run : seed.agents) rec.agents.push_back(ToRecord(run, config, seed.index));
  }
  return rec;
}

records::RunRecord ToRecord(const bench::ExperimentResult& r) {
  records::RunRecord out;
  out.name = r.config.name;
  out.config_path = r.config_path;
  out.config_dump = r.config_dump;
  out.revision = r.revision;
  out.config_hash = r.config_hash;
  out.seed = r.config.seed;
  out.threads = r.threads;
  out.field_width = r.config.spec.field.width;
  out.field_length = r.config.spec.field.length;
  out.control_period = r.config.spec.episode.control_period;
  out.behaviours = r.config.spec.opponent.behaviours;
  out.modules = r.modules;
  out.module_of_behaviour = r.module_of_behaviour;
  for (const auto& c : bench::DeclaredContrasts()) {
    out.contrasts.push_back({c.a, c.b, c.question, r.config.eval.equivalence_margin});
  }
  for (const auto& seed : r.seeds) out.learn_seeds.push_back(ToRecord(seed, r.config));
  out.figure_agent = r.figure_agent;
  out.figure_trial = r.figure_trial;
  out.figure = ToTraceRows(r.figure);
  out.explore_seconds = r.explore_seconds;
  out.plan_seconds = r.plan_seconds;
  out.eval_seconds = r.eval_seconds;
  out.total_seconds = r.total_seconds;
  return out;
}

std::vector<records::TraceRow> ToTraceRows(const sim::TrialResult& traced) {
  std::vector<records::TraceRow> rows;
  for (const auto& s : traced.trace) {
    rows.push_back({s.step, s.robot_x, s.robot_y, s.robot_theta, s.ball_x, s.ball_y, s.opp_x, s.opp_y, s.behaviour,
                    s.module, s.gates});
  }
  return rows;
}

bench::LearnSeedResult FromRecord(const records::LearnSeedRecord& s) {
  bench::LearnSeedResult r;
  static_cast<records::LearnSeedRecord&>(r) = s;
  r.records::LearnSeedRecord::agents.clear();
  return r;
}

bench::AgentRun FromRecord(const records::AgentRecord& agent) {
  bench::AgentRun run;
  run.name = agent.name;
  run.seconds = agent.seconds;
  for (const auto& t : agent.trials) {
    sim::TrialResult r;
    r.outcome = OutcomeNamed(t.outcome);
    r.steps = t.steps;
    r.collided = t.collided;
    r.final_ball_distance = t.final_ball_distance;
    r.final_opponent_distance = t.final_opponent_distance;
    run.trials.push_back(std::move(r));
  }
  run.diagnostics = agent.diagnostics;
  run.stop = agent.stop;
  return run;
}

}  // namespace mmrl::app
