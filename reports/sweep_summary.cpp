#include "reports/sweep_summary.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <limits>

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

// 64-bit FNV-1a over what makes two comparisons the same hypothesis: which agents, on which
// learning seeds, ran which trials (index, seed, outcome, steps).
class Fingerprint {
 public:
  void Text(const std::string& s) {
    for (const unsigned char c : s) h_ = (h_ ^ c) * 0x100000001b3ULL;
    h_ = (h_ ^ 0xff) * 0x100000001b3ULL;  // a separator no text ends with
  }
  void Number(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) h_ = (h_ ^ ((v >> (8 * i)) & 0xff)) * 0x100000001b3ULL;
  }
  void Trials(int seed, const AgentRecord& a) {
    Number(static_cast<std::uint64_t>(seed));
    Text(a.name);
    Number(a.trials.size());
    for (const auto& t : a.trials) {
      Number(t.seed);
      Text(t.outcome);
      Number(static_cast<std::uint64_t>(t.steps));
    }
  }
  std::uint64_t Value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

// The fingerprint of `agent` against `baseline` (resolved per seed in `used`, or itself) at a point.
std::uint64_t Hypothesis(const RunRecord& run, const std::string& agent, const std::vector<std::string>& used) {
  Fingerprint f;
  for (std::size_t k = 0; k < run.learn_seeds.size(); ++k) {
    const LearnSeedRecord& seed = run.learn_seeds[k];
    if (const AgentRecord* a = seed.Agent(agent)) f.Trials(seed.index, *a);
    if (k < used.size()) {
      if (const AgentRecord* b = seed.Agent(used[k])) f.Trials(seed.index, *b);
    }
  }
  return f.Value();
}

// The fingerprint of a declared contrast at a point: the concrete agents of each seed and their trials.
std::uint64_t Hypothesis(const RunRecord& run, const ContrastSummary& c) {
  Fingerprint f;
  f.Text(c.a + " - " + c.b);
  if (c.margin > 0.0) f.Text(fmt::format(" within {}", c.margin));  // its equivalence test differs with it
  for (std::size_t k = 0; k < run.learn_seeds.size(); ++k) {
    const LearnSeedRecord& seed = run.learn_seeds[k];
    for (const auto* used : {&c.a_used, &c.b_used}) {
      if (k >= used->size()) continue;
      if (const AgentRecord* a = seed.Agent((*used)[k])) f.Trials(seed.index, *a);
    }
  }
  return f.Value();
}

// The declared contrasts of every point (s.declared, filled per point), Holm-adjusted over the
// whole sweep, and so are their equivalence tests (TOST). Contrasts without a test (one seed) or
// whose t test does not hold (an agent stopped by an adaptive budget) are not in the family:
// their Holm p's stay NaN.
void AdjustDeclared(const SweepRecord& sweep, SweepSummary& s) {
  std::map<std::uint64_t, std::size_t> distinct;
  std::vector<double> p, tost;  // the same family for the equivalence tests
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::size_t>> members;  // ((point, contrast), p index)
  for (std::size_t i = 0; i < s.declared.size(); ++i) {
    const RunRecord& run = sweep.points[i].run;
    for (std::size_t c = 0; c < s.declared[i].contrasts.size(); ++c) {
      ContrastSummary& contrast = s.declared[i].contrasts[c];
      contrast.holm_p = contrast.tost_holm_p = std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(contrast.mean.p) || contrast.descriptive_only) continue;
      const auto [it, added] = distinct.emplace(Hypothesis(run, contrast), p.size());
      if (added) p.push_back(contrast.mean.p), tost.push_back(contrast.tost_p);
      members.push_back({{i, c}, it->second});
    }
  }
  const std::vector<double> holm = Holm(p), tost_holm = Holm(tost);
  for (const auto& [at, i] : members) {
    s.declared[at.first].contrasts[at.second].holm_p = holm[i];
    s.declared[at.first].contrasts[at.second].tost_holm_p = tost_holm[i];
  }
  s.declared_hypotheses = static_cast<int>(distinct.size());
}

// The cell of gated agent `agent` at `point` (`sum` its summary): its rate, identification,
// adaptive stops and contrasts with each baseline, and into `key` each comparison's fingerprint.
SweepCell MakeCell(const SweepPointRecord& point, const std::string& agent, const Summary& sum,
                   const std::vector<std::string>& baselines, std::map<std::string, std::uint64_t>& key) {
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
    if (d.name == agent) {
      cell.accuracy = d.mean_accuracy;
      cell.median_latency = d.median_latency;
      cell.identified_within_30 = d.identified_within_30;
    }
  }
  for (const auto& seed : point.run.learn_seeds) {
    const AgentRecord* a = seed.Agent(agent);
    if (a == nullptr) continue;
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
  for (const auto& b : baselines) {
    if (auto c = CompareAcrossSeeds(point.run, {agent, b, ""})) {
      key[b] = Hypothesis(point.run, agent, c->b_used);
      cell.vs.push_back({b, std::move(*c), 1.0, 1.0});
    }
  }
  if (cell.stop)
    key[""] = Hypothesis(point.run, agent, std::vector<std::string>(point.run.learn_seeds.size(), cell.stop->baseline));
  return cell;
}

// One family per baseline (Holm and BH over the distinct results), and e-BH over the adaptive
// stops; `same` holds each cell's fingerprints, `budget` each point's trials of a whole unit.
void AdjustCells(SweepSummary& s, const std::vector<std::map<std::string, std::uint64_t>>& same,
                 std::map<int, long>& budget) {
  // One family per baseline: every (point, gated agent) against it. Points where the agent and the
  // baseline ran exactly the same trials on every seed (a setting that cannot change what the agent
  // does, such as eq. 3's lambda) are one hypothesis, not several: the adjustment counts distinct
  // results only.
  for (const auto& b : s.baselines) {
    std::map<std::uint64_t, std::size_t> distinct;  // fingerprint -> index into p
    std::vector<double> p;
    std::vector<std::pair<SweepContrast*, std::size_t>> members;
    for (std::size_t c = 0; c < s.cells.size(); ++c) {
      SweepCell& cell = s.cells[c];
      for (auto& v : cell.vs) {
        if (v.baseline != b) continue;
        const auto [it, added] = distinct.emplace(same[c].at(b), p.size());
        if (added) p.push_back(v.contrast.mean.p);
        members.push_back({&v, it->second});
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
  std::map<std::uint64_t, std::size_t> distinct;
  std::vector<double> e;
  std::vector<std::pair<SweepStop*, std::size_t>> members;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    SweepCell& cell = s.cells[c];
    if (!cell.stop) continue;
    const auto [it, added] = distinct.emplace(same[c].at(""), e.size());
    if (added) e.push_back(std::exp(std::min(cell.stop->log_e, 700.0)));
    members.push_back({&*cell.stop, it->second});
    s.adaptive_baseline = cell.stop->baseline;
    s.adaptive_alpha = cell.stop->alpha;
    s.adaptive_trials_run += cell.pooled_trials;
    s.adaptive_budget += static_cast<long>(cell.stop->seeds) * budget[cell.point];
  }
  const std::vector<double> ebh = EBenjaminiHochberg(e);
  for (const auto& [stop, i] : members) stop->ebh = ebh[i];
  s.adaptive_hypotheses = static_cast<int>(distinct.size());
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
  const auto is_baseline = [&](const std::string& name) {
    return std::find(s.baselines.begin(), s.baselines.end(), name) != s.baselines.end() || name.rfind("fixed-", 0) == 0;
  };
  for (const auto& a : Summarise(first).agents) {
    if (is_baseline(a.name)) s.baseline_rates.push_back(a);
  }
  std::map<int, long> budget;  // per point: the trials of a whole unit (the baselines always run them all)
  // Per cell: per baseline, and for its adaptive stops, the fingerprint of the comparison (equal
  // fingerprints: one hypothesis).
  std::vector<std::map<std::string, std::uint64_t>> same;
  for (const auto& point : sweep.points) {
    const Summary sum = Summarise(point.run);
    s.declared.push_back({point.index, sum.contrasts});
    std::vector<AgentAcross>& rates = s.baseline_rates_by_point.emplace_back();
    for (const auto& a : sum.agents) {
      if (is_baseline(a.name)) rates.push_back(a);
    }
    for (const auto& seed : point.run.learn_seeds) {
      for (const auto& a : seed.agents)
        budget[point.index] = std::max(budget[point.index], static_cast<long>(a.trials.size()));
    }
    for (const auto& agent : s.gated_agents) {
      std::map<std::string, std::uint64_t> key;
      s.cells.push_back(MakeCell(point, agent, sum, s.baselines, key));
      same.push_back(std::move(key));
    }
  }
  AdjustCells(s, same, budget);
  AdjustDeclared(sweep, s);
  return s;
}

}  // namespace mmrl::reports
