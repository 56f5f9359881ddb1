#include "app/run_record.h"

#include <stdexcept>

#include "bench/experiment/agent_registry.h"

namespace mmrl::app {
namespace {

reports::TrialRecord ToRecord(const sim::TrialResult& t, std::uint64_t seed) {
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

reports::DiagnosticsRecord ToRecord(const bench::GateDiagnostics& d) {
  reports::DiagnosticsRecord r;
  r.steps = d.steps;
  r.correct = d.correct;
  r.confusion = d.confusion;
  for (const auto& l : d.latencies) r.latencies.push_back({l.steps, l.censored});
  r.entropy_sum = d.entropy_sum;
  r.entropy_steps = d.entropy_steps;
  r.disagree = d.disagree;
  r.costly = d.costly;
  return r;
}

reports::AgentRecord ToRecord(const bench::AgentRun& run, const bench::ExperimentConfig& config, int learn_seed) {
  const bench::AgentEntry* entry = bench::FindAgent(run.name);
  reports::AgentRecord a;
  a.name = run.name;
  a.seconds = run.seconds;
  if (entry) {
    a.description = entry->description;
    a.group = entry->group;
    a.gated = entry->reads_gate;
    if (entry->paper) a.paper = reports::PublishedRate{entry->paper->successes, entry->paper->trials};
  }
  const bench::SeedPlan seeds = bench::EvaluationSeeds(config, learn_seed);
  for (std::size_t i = 0; i < run.trials.size(); ++i) a.trials.push_back(ToRecord(run.trials[i], seeds.Seed(i)));
  if (run.diagnostics) a.diagnostics = ToRecord(*run.diagnostics);
  a.stop = run.stop;
  return a;
}

reports::LearnSeedRecord ToRecord(const bench::LearnSeedResult& seed, const bench::ExperimentConfig& config,
                                  bool with_agents) {
  reports::LearnSeedRecord rec;
  rec.index = seed.index;
  rec.explored_transitions = seed.transitions;
  rec.heldout_transitions = seed.heldout_transitions;
  rec.cross_logloss = seed.cross_logloss;
  rec.self_assignment = seed.self_assignment;
  rec.explore_seconds = seed.explore_seconds;
  rec.plan_seconds = seed.plan_seconds;
  rec.eval_seconds = seed.eval_seconds;
  if (with_agents) {
    for (const auto& run : seed.agents) rec.agents.push_back(ToRecord(run, config, seed.index));
  }
  for (const auto& p : seed.plans) {
    rec.plans.push_back({p.name, p.form, p.method, p.iterations, p.sweeps, p.converged, p.residual, p.error_bound,
                         p.nonzeros, p.seconds});
  }
  return rec;
}

reports::RunRecord ToRecord(const bench::ExperimentResult& r) {
  reports::RunRecord out;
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
  for (const auto& c : bench::DeclaredContrasts()) out.contrasts.push_back({c.a, c.b, c.question});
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

std::vector<reports::TraceRow> ToTraceRows(const sim::TrialResult& traced) {
  std::vector<reports::TraceRow> rows;
  for (const auto& s : traced.trace) {
    rows.push_back({s.step, s.robot_x, s.robot_y, s.robot_theta, s.ball_x, s.ball_y, s.opp_x, s.opp_y, s.behaviour,
                    s.module, s.gates});
  }
  return rows;
}

bench::LearnSeedResult FromRecord(const reports::LearnSeedRecord& s) {
  bench::LearnSeedResult r;
  r.index = s.index;
  r.transitions = s.explored_transitions;
  r.heldout_transitions = s.heldout_transitions;
  r.cross_logloss = s.cross_logloss;
  r.self_assignment = s.self_assignment;
  r.explore_seconds = s.explore_seconds;
  r.plan_seconds = s.plan_seconds;
  r.eval_seconds = s.eval_seconds;
  for (const auto& p : s.plans) {
    r.plans.push_back({p.name, p.form, p.method, p.iterations, p.sweeps, p.converged, p.residual, p.error_bound,
                       p.nonzeros, p.seconds});
  }
  return r;
}

bench::AgentRun FromRecord(const reports::AgentRecord& agent) {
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
  if (agent.diagnostics) {
    const reports::DiagnosticsRecord& d = *agent.diagnostics;
    bench::GateDiagnostics g;
    g.steps = d.steps;
    g.correct = d.correct;
    g.confusion = d.confusion;
    for (const auto& l : d.latencies) g.latencies.push_back({l.time, l.censored});
    g.entropy_sum = d.entropy_sum;
    g.entropy_steps = d.entropy_steps;
    g.disagree = d.disagree;
    g.costly = d.costly;
    run.diagnostics = g;
  }
  run.stop = agent.stop;
  return run;
}

}  // namespace mmrl::app
