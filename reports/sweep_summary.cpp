#include "reports/sweep_summary.h"

#include <algorithm>
#include <cmath>

namespace mmrl::reports {
namespace {

bool Ran(const RunRecord& run, const std::string& name) {
  if (run.learn_seeds.empty()) return false;
  if (name.rfind("best:", 0) == 0) {
    for (const auto& a : run.learn_seeds[0].agents) {
      if (a.group == name.substr(5)) return true;
    }
    return false;
  }
  return run.learn_seeds[0].Agent(name) != nullptr;
}

}  // namespace

SweepSummary SummariseSweep(const SweepRecord& sweep) {
  SweepSummary s;
  if (sweep.points.empty() || sweep.points[0].run.learn_seeds.empty()) return s;
  const RunRecord& first = sweep.points[0].run;
  s.learn_seeds = static_cast<int>(first.learn_seeds.size());
  for (const auto& a : first.learn_seeds[0].agents) {
    if (a.gated) s.gated_agents.push_back(a.name);
  }
  for (const char* b : {"one-module", "oracle", "best:fixed"}) {
    if (Ran(first, b)) s.baselines.push_back(b);
  }
  const Summary base = Summarise(first);
  for (const auto& a : base.agents) {
    const bool is_baseline = std::find(s.baselines.begin(), s.baselines.end(), a.name) != s.baselines.end();
    if (is_baseline || a.name.rfind("fixed-", 0) == 0) s.baseline_rates.push_back(a);
  }

  std::map<int, long> budget;  // per point: the trials of a whole unit (the baselines always run them all)
  std::vector<std::string> same;  // per cell: its agent's trials on every seed, as text (equal text: one result)
  for (const auto& point : sweep.points) {
    const Summary sum = Summarise(point.run);
    for (const auto& seed : point.run.learn_seeds) {
      for (const auto& a : seed.agents) budget[point.index] = std::max(budget[point.index], static_cast<long>(a.trials.size()));
    }
    for (const auto& agent : s.gated_agents) {
      SweepCell cell;
      cell.point = point.index;
      cell.agent = agent;
      for (const auto& a : sum.agents) {
        if (a.name == agent) {
          cell.rate = a.mean;
          cell.trials = a.trials / std::max<long>(1, static_cast<long>(a.rates.size()));
          cell.pooled_successes = a.successes;
          cell.pooled_trials = a.trials;
          if (a.trials > 0) {
            cell.wilson = Wilson(a.successes, a.trials);
            cell.clopper_pearson = ClopperPearson(a.successes, a.trials);
          }
        }
      }
      for (const auto& d : sum.diagnostics) {
        if (d.name == agent) cell.accuracy = d.mean_accuracy;
      }
      std::string key = agent;
      for (const auto& seed : point.run.learn_seeds) {
        const AgentRecord* a = seed.Agent(agent);
        if (a == nullptr) continue;
        key += "|";
        for (const auto& t : a->trials) key += t.outcome.substr(0, 1) + std::to_string(t.steps) + ",";
        const long n = static_cast<long>(a->trials.size());
        cell.min_trials = cell.min_trials == 0 ? n : std::min(cell.min_trials, n);
        cell.max_trials = std::max(cell.max_trials, n);
        if (!a->stop) continue;
        if (!cell.stop) cell.stop = SweepStop{a->stop->baseline, a->stop->alpha, 0, 0, 0, 0.0, 1.0};
        ++cell.stop->seeds;
        cell.stop->decided += a->stop->decided;
        cell.stop->agent_better += a->stop->decided && a->stop->agent_wins > a->stop->baseline_wins;
        cell.stop->log_e += std::log(a->stop->e_value);
      }
      for (const auto& b : s.baselines) {
        if (auto c = CompareAcrossSeeds(point.run, {agent, b, ""})) cell.vs.push_back({b, std::move(*c), 1.0, 1.0});
      }
      same.push_back(std::move(key));
      s.cells.push_back(std::move(cell));
    }
  }
  // One family per baseline: every (point, gated agent) against it. Points where the agent ran
  // exactly the same trials on every seed (a setting that cannot change what it does, such as
  // eq. 3's lambda) are one hypothesis, not several: the adjustment counts distinct results only.
  for (const auto& b : s.baselines) {
    std::vector<std::string> distinct;
    std::vector<double> p;
    std::vector<std::pair<SweepContrast*, std::size_t>> members;
    for (std::size_t c = 0; c < s.cells.size(); ++c) {
      SweepCell& cell = s.cells[c];
      for (auto& v : cell.vs) {
        if (v.baseline != b) continue;
        const std::string& key = same[c];
        auto it = std::find(distinct.begin(), distinct.end(), key);
        if (it == distinct.end()) {
          distinct.push_back(key);
          p.push_back(v.contrast.mean.p);
          it = distinct.end() - 1;
        }
        members.push_back({&v, static_cast<std::size_t>(it - distinct.begin())});
      }
    }
    const std::vector<double> holm = Holm(p), bh = BenjaminiHochberg(p);
    for (const auto& [v, h] : members) {
      v->holm_p = holm[h];
      v->bh_p = bh[h];
    }
    s.hypotheses[b] = static_cast<int>(distinct.size());
  }
  // e-BH over the cells with adaptive budgets; cells with the same trials count once, as above.
  std::vector<std::string> distinct;
  std::vector<double> e;
  std::vector<std::pair<SweepStop*, std::size_t>> members;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    SweepCell& cell = s.cells[c];
    if (!cell.stop) continue;
    const std::string& key = same[c];
    auto it = std::find(distinct.begin(), distinct.end(), key);
    if (it == distinct.end()) {
      distinct.push_back(key);
      e.push_back(std::exp(std::min(cell.stop->log_e, 700.0)));
      it = distinct.end() - 1;
    }
    members.push_back({&*cell.stop, static_cast<std::size_t>(it - distinct.begin())});
    s.adaptive_trials_run += cell.pooled_trials;
    s.adaptive_budget += static_cast<long>(cell.stop->seeds) * budget[cell.point];
  }
  const std::vector<double> ebh = EBenjaminiHochberg(e);
  for (const auto& [stop, i] : members) stop->ebh = ebh[i];
  s.adaptive_hypotheses = static_cast<int>(distinct.size());
  return s;
}

}  // namespace mmrl::reports
