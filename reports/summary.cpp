#include "reports/summary.h"

#include "reports/barnard.h"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace mmrl::reports {

AgentSummary SummariseAgent(const AgentRecord& agent) {
  AgentSummary s;
  s.name = agent.name;
  s.paper = agent.paper;
  s.trials = static_cast<long>(agent.trials.size());
  long success_steps = 0;
  for (const auto& t : agent.trials) {
    ++s.outcomes[t.outcome];
    if (t.success) {
      ++s.successes;
      success_steps += t.steps;
    }
  }
  if (s.trials > 0) {
    s.rate = static_cast<double>(s.successes) / static_cast<double>(s.trials);
    s.wilson = Wilson(s.successes, s.trials);
  }
  s.mean_steps_success = s.successes > 0 ? static_cast<double>(success_steps) / static_cast<double>(s.successes) : 0.0;
  return s;
}

Comparison Compare(const AgentRecord& a, const AgentRecord& b) {
  const std::size_t common = std::min(a.trials.size(), b.trials.size());
  if (common == 0) throw std::invalid_argument("Compare: '" + a.name + "' and '" + b.name + "' share no trials");
  const auto stopped_there = [common](const AgentRecord& r) {  // an adaptive unit that stopped after `common` trials
    return r.trials.size() == common && r.stop && static_cast<std::size_t>(r.stop->trials) == common;
  };
  if (a.trials.size() != b.trials.size() && !stopped_there(a) && !stopped_there(b)) {
    throw std::invalid_argument("Compare: '" + a.name + "' ran " + std::to_string(a.trials.size()) + " trials and '" +
                                b.name + "' " + std::to_string(b.trials.size()) +
                                ", and the shorter is not an adaptive unit that stopped there (a record cut short?)");
  }
  Comparison c;
  c.a = a.name;
  c.b = b.name;
  for (std::size_t i = 0; i < common; ++i) {
    if (a.trials[i].seed != b.trials[i].seed) {
      throw std::invalid_argument("Compare: trial " + std::to_string(i) + " of '" + a.name + "' and '" + b.name +
                                  "' ran different seeds: the comparison would not be paired");
    }
    const bool sa = a.trials[i].success, sb = b.trials[i].success;
    if (sa && sb)
      ++c.pairs.both;
    else if (sa)
      ++c.pairs.a_only;
    else if (sb)
      ++c.pairs.b_only;
    else
      ++c.pairs.neither;
  }
  const long n = c.pairs.N();
  const long ka = c.pairs.both + c.pairs.a_only, kb = c.pairs.both + c.pairs.b_only;
  c.difference = static_cast<double>(ka - kb) / static_cast<double>(n);
  c.interval = NewcombePairedDifference(c.pairs);
  c.fisher_p = FisherExactTwoSided(ka, n, kb, n);
  c.mcnemar_p = McNemarExact(c.pairs);
  if (a.paper && b.paper) {
    c.paper_fisher_p = FisherExactTwoSided(a.paper->successes, a.paper->trials, b.paper->successes, b.paper->trials);
  }
  return c;
}

namespace {

double Rate(const AgentRecord& a) {
  long k = 0;
  for (const auto& t : a.trials) k += t.success;
  return a.trials.empty() ? 0.0 : static_cast<double>(k) / static_cast<double>(a.trials.size());
}

constexpr const char* kBest = "best:";

// The concrete agent `name` stands for on learning seed k: itself, or for "best:<group>" the
// group's member with the highest mean rate over the other seeds (all seeds when there is only
// one; ties go to the first in report order). "" when nothing of that name or group ran.
std::string Resolve(const RunRecord& run, const std::string& name, std::size_t k) {
  if (name.rfind(kBest, 0) != 0) return run.learn_seeds[k].Agent(name) ? name : "";
  const std::string group = name.substr(std::char_traits<char>::length(kBest));
  std::string best;
  double best_rate = -1.0;
  for (const auto& member : run.learn_seeds[k].agents) {
    if (member.group != group) continue;
    double sum = 0.0;
    int n = 0;
    for (std::size_t j = 0; j < run.learn_seeds.size(); ++j) {
      if (j == k && run.learn_seeds.size() > 1) continue;
      sum += Rate(*run.learn_seeds[j].Agent(member.name));
      ++n;
    }
    if (sum / n > best_rate) {
      best_rate = sum / n;
      best = member.name;
    }
  }
  return best;
}

DiagnosticsSummary Diagnostics(const RunRecord& run, const std::string& name) {
  DiagnosticsSummary d;
  d.name = name;
  std::vector<TimeToEvent> latencies;
  double entropy = 0.0, steps = 0.0, disagree = 0.0, costly = 0.0;
  long entropy_steps = 0;
  std::vector<double> pinned, behaviour_steps;
  for (const auto& seed : run.learn_seeds) {
    const DiagnosticsRecord& r = *seed.Agent(name)->diagnostics;
    pinned.resize(std::max(pinned.size(), r.confusion.size()), 0.0);
    behaviour_steps.resize(pinned.size(), 0.0);
    for (std::size_t b = 0; b < r.confusion.size(); ++b) {
      for (long v : r.confusion[b]) behaviour_steps[b] += static_cast<double>(v);
      if (b < r.pinned.size()) pinned[b] += r.pinned[b];
    }
    d.accuracy.push_back(r.steps > 0 ? static_cast<double>(r.correct) / static_cast<double>(r.steps) : 0.0);
    if (d.confusion.empty())
      d.confusion = r.confusion;
    else {
      for (std::size_t i = 0; i < r.confusion.size(); ++i) {
        for (std::size_t j = 0; j < r.confusion[i].size(); ++j) d.confusion[i][j] += r.confusion[i][j];
      }
    }
    latencies.insert(latencies.end(), r.latencies.begin(), r.latencies.end());
    entropy += r.entropy_sum;
    entropy_steps += r.entropy_steps;
    steps += static_cast<double>(r.steps);
    disagree += static_cast<double>(r.disagree);
    costly += static_cast<double>(r.costly);
  }
  d.mean_accuracy = StudentT(d.accuracy);
  d.latency = KaplanMeier(latencies);
  d.switches = static_cast<long>(latencies.size());
  for (const auto& l : latencies) d.censored += l.censored;
  d.median_latency = SurvivalQuantile(d.latency, 0.5);
  d.identified_within_30 = 1.0 - SurvivalAt(d.latency, 29);
  d.mean_entropy = entropy_steps > 0 ? entropy / static_cast<double>(entropy_steps) : -1.0;
  d.disagreement = steps > 0 ? disagree / steps : 0.0;
  d.costly = steps > 0 ? costly / steps : 0.0;
  for (std::size_t b = 0; b < pinned.size(); ++b)
    d.pinned_share.push_back(behaviour_steps[b] > 0 ? pinned[b] / behaviour_steps[b] : 0.0);
  return d;
}

}  // namespace

std::optional<ContrastSummary> CompareAcrossSeeds(const RunRecord& run, const Contrast& contrast,
                                                  std::vector<Comparison>* per_seed) {
  ContrastSummary c;
  c.a = contrast.a;
  c.b = contrast.b;
  c.question = contrast.question;
  c.leave_one_out = run.learn_seeds.size() > 1;
  if (run.learn_seeds.empty()) return std::nullopt;
  std::vector<Comparison> comparisons;
  for (std::size_t k = 0; k < run.learn_seeds.size(); ++k) {
    const std::string a = Resolve(run, contrast.a, k), b = Resolve(run, contrast.b, k);
    if (a.empty() || b.empty() || a == b) return std::nullopt;
    const Comparison cmp = Compare(*run.learn_seeds[k].Agent(a), *run.learn_seeds[k].Agent(b));
    c.a_used.push_back(a);
    c.b_used.push_back(b);
    c.differences.push_back(cmp.difference);
    c.seeds_a_better += cmp.difference > 0;
    comparisons.push_back(cmp);
  }
  c.mean = StudentT(c.differences);
  c.margin = contrast.margin;
  c.tost_p = EquivalenceP(c.differences, contrast.margin);
  if (per_seed) *per_seed = std::move(comparisons);
  return c;
}

namespace {

// Agent `i` across the learning seeds: its rates, their mean with a t interval, its outcomes.
AgentAcross Across(const RunRecord& run, std::size_t i) {
  AgentAcross a;
  a.name = run.learn_seeds[0].agents[i].name;
  a.description = run.learn_seeds[0].agents[i].description;
  a.paper = run.learn_seeds[0].agents[i].paper;
  for (const auto& seed : run.learn_seeds) {
    const AgentSummary one = SummariseAgent(seed.agents[i]);
    a.rates.push_back(one.rate);
    a.successes += one.successes;
    a.trials += one.trials;
    for (const auto& [outcome, n] : one.outcomes) a.outcomes[outcome] += n;
  }
  a.mean = StudentT(a.rates);
  a.min = *std::min_element(a.rates.begin(), a.rates.end());
  a.max = *std::max_element(a.rates.begin(), a.rates.end());
  return a;
}

// The declared contrasts across seeds (those whose agents ran), each seed's paired comparison,
// Barnard's test on learning seed 0, and Holm's adjustment over the family.
void SummariseContrasts(const RunRecord& run, const std::function<bool(const std::vector<std::string>&)>& stopped,
                        Summary& s) {
  for (const auto& contrast : run.contrasts) {
    std::vector<Comparison> per_seed;
    auto c = CompareAcrossSeeds(run, contrast, &per_seed);
    if (!c) continue;  // an agent of it did not run: leave the contrast out (and its trial-level tests)
    for (std::size_t k = 0; k < per_seed.size(); ++k) {
      per_seed[k].descriptive_only = stopped({per_seed[k].a, per_seed[k].b});
      s.seeds[k].comparisons.push_back(per_seed[k]);
    }
    c->descriptive_only = stopped(c->a_used) || stopped(c->b_used);
    s.contrasts.push_back(std::move(*c));
  }
  if (!s.seeds.empty()) {  // Barnard's test is costly (about 0.05 s at 1000 per arm): learning seed 0's only
    for (auto& c : s.seeds[0].comparisons) {
      const long n = c.pairs.N();
      if (n > 0 && n <= 5000) {
        c.barnard_p = BarnardExact(c.pairs.both + c.pairs.a_only, n, c.pairs.both + c.pairs.b_only, n).p;
      }
    }
  }
  std::vector<double> p, tost;
  for (const auto& c : s.contrasts) p.push_back(c.mean.p), tost.push_back(c.tost_p);
  const std::vector<double> adjusted = Holm(p), tost_adjusted = Holm(tost);
  for (std::size_t i = 0; i < s.contrasts.size(); ++i) {
    s.contrasts[i].holm_p = adjusted[i];
    s.contrasts[i].tost_holm_p = tost_adjusted[i];
  }
}

// The held-out cross log-loss matrix, averaged over the seeds that have one.
std::vector<std::vector<double>> MeanCrossLogLoss(const RunRecord& run) {
  std::vector<std::vector<double>> mean;
  int with_loss = 0;
  for (const auto& seed : run.learn_seeds) {
    if (seed.cross_logloss.empty()) continue;
    if (mean.empty()) {
      mean.assign(seed.cross_logloss.size(), std::vector<double>(seed.cross_logloss.size(), 0.0));
    }
    for (std::size_t i = 0; i < seed.cross_logloss.size(); ++i) {
      for (std::size_t j = 0; j < seed.cross_logloss[i].size(); ++j) mean[i][j] += seed.cross_logloss[i][j];
    }
    ++with_loss;
  }
  for (auto& row : mean) {
    for (double& v : row) v /= with_loss;
  }
  return mean;
}

}  // namespace

Summary Summarise(const RunRecord& run) {
  Summary s;
  s.learn_seeds = static_cast<int>(run.learn_seeds.size());
  const std::vector<std::string> names = run.AgentNames();
  for (const auto& seed : run.learn_seeds) {
    if (seed.agents.size() != names.size())
      throw std::invalid_argument("Summarise: learning seeds ran different agents");
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (seed.agents[i].name != names[i])
        throw std::invalid_argument("Summarise: learning seeds ran different agents");
    }
  }
  for (const auto& seed : run.learn_seeds) {
    for (const auto& a : seed.agents) {
      const auto& adaptive = s.adaptive_agents;
      if (a.stop && std::find(adaptive.begin(), adaptive.end(), a.name) == adaptive.end())
        s.adaptive_agents.push_back(a.name);
    }
  }
  const auto stopped = [&](const std::vector<std::string>& agents) {
    for (const auto& n : agents) {
      if (std::find(s.adaptive_agents.begin(), s.adaptive_agents.end(), n) != s.adaptive_agents.end()) return true;
    }
    return false;
  };
  if (!run.learn_seeds.empty()) {  // the budget: an adaptive unit may have stopped before it
    for (const auto& a : run.learn_seeds[0].agents)
      s.trials_per_seed = std::max(s.trials_per_seed, static_cast<long>(a.trials.size()));
  }

  for (std::size_t i = 0; i < names.size(); ++i) s.agents.push_back(Across(run, i));

  for (std::size_t k = 0; k < run.learn_seeds.size(); ++k) {
    SeedSummary seed;
    seed.index = run.learn_seeds[k].index;
    for (const auto& a : run.learn_seeds[k].agents) seed.agents.push_back(SummariseAgent(a));
    s.seeds.push_back(std::move(seed));
  }

  SummariseContrasts(run, stopped, s);

  for (std::size_t i = 0; i < names.size(); ++i) {
    bool all = true;
    for (const auto& seed : run.learn_seeds) all = all && seed.agents[i].diagnostics.has_value();
    if (all && !run.learn_seeds.empty()) s.diagnostics.push_back(Diagnostics(run, names[i]));
  }

  s.cross_logloss = MeanCrossLogLoss(run);
  s.self_assignment = SummariseSelfAssignment(run);
  return s;
}

}  // namespace mmrl::reports
