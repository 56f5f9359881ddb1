#include "bench/experiment/diagnostics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "solver/value_iteration.h"

namespace mmrl::bench {

records::DiagnosticsRecord Diagnose(std::span<const sim::TrialResult> trials, const core::LearnedSystem& system,
                                    int behaviours) {
  const int M = static_cast<int>(system.modules.size());
  records::DiagnosticsRecord d;
  d.confusion.assign(static_cast<std::size_t>(behaviours), std::vector<long>(static_cast<std::size_t>(M), 0));
  d.pinned.assign(static_cast<std::size_t>(behaviours), 0);
  std::vector<int> greedy(static_cast<std::size_t>(M));
  for (const sim::TrialResult& trial : trials) {
    const auto& brief = trial.brief;
    int open_switch = -1;  // step of the switch not yet identified, -1: none
    for (std::size_t t = 0; t < brief.size(); ++t) {
      const sim::StepBrief& b = brief[t];
      if (b.module < 0) continue;
      if (b.behaviour < 0 || b.behaviour >= behaviours || b.module >= M) {
        throw std::invalid_argument("Diagnose: a brief names a behaviour or module this system does not have");
      }
      const int truth = system.map.ModuleOf(b.behaviour);
      const bool right = b.module == truth;
      if (t > 0 && system.map.ModuleOf(brief[t - 1].behaviour) != truth) {
        // Switched again before identification: no event at latencies 0 .. t-1-open, censored there.
        if (open_switch >= 0) d.latencies.push_back({static_cast<int>(t) - 1 - open_switch, true});
        open_switch = static_cast<int>(t);
      }
      if (open_switch >= 0 && right) {
        d.latencies.push_back({static_cast<int>(t) - open_switch, false});
        open_switch = -1;
      }
      ++d.steps;
      d.correct += right;
      ++d.confusion[static_cast<std::size_t>(b.behaviour)][static_cast<std::size_t>(b.module)];
      d.pinned[static_cast<std::size_t>(b.behaviour)] += b.pinned;
      if (b.gate_entropy >= 0.0f) {
        d.entropy_sum += b.gate_entropy;
        ++d.entropy_steps;
      }
      core::Observation seen;  // what the brief keeps of the step's observation
      seen.ball_cell = b.ball_cell;
      seen.opp_cell = b.opp_cell;
      seen.heading = b.heading;
      const int s = core::StateOf(system.cells, seen);
      bool all_same = true;
      for (int m = 0; m < M; ++m) {
        greedy[static_cast<std::size_t>(m)] = solver::GreedyAction(system.modules[static_cast<std::size_t>(m)].Q, s);
        all_same = all_same && greedy[static_cast<std::size_t>(m)] == greedy[0];
      }
      d.disagree += !all_same;
      d.costly += greedy[static_cast<std::size_t>(b.module)] != greedy[static_cast<std::size_t>(truth)];
    }
    // The trial ended first: the last latency observed without the event is size-1-open.
    if (open_switch >= 0) d.latencies.push_back({static_cast<int>(brief.size()) - 1 - open_switch, true});
  }
  return d;
}

std::vector<std::vector<long>> ByMajority(const std::vector<std::vector<long>>& confusion,
                                          const std::vector<int>& majority, int behaviours) {
  std::vector<std::vector<long>> out(confusion.size(), std::vector<long>(static_cast<std::size_t>(behaviours), 0));
  for (std::size_t b = 0; b < confusion.size(); ++b) {
    if (confusion[b].size() != majority.size()) throw std::invalid_argument("ByMajority: one majority per module");
    for (std::size_t m = 0; m < majority.size(); ++m) {
      if (majority[m] < 0 || majority[m] >= behaviours)
        throw std::invalid_argument("ByMajority: a majority out of range");
      out[b][static_cast<std::size_t>(majority[m])] += confusion[b][m];
    }
  }
  return out;
}

std::vector<core::ModuleRun> ModuleRuns(std::span<const sim::TrialResult> trials) {
  std::vector<core::ModuleRun> runs;
  for (const sim::TrialResult& trial : trials) {
    for (std::size_t t = 0; t < trial.brief.size(); ++t) {
      const int m = trial.brief[t].module;
      if (m < 0) continue;
      if (t > 0 && trial.brief[t - 1].module == m)
        ++runs.back().length;
      else
        runs.push_back({m, 1});
    }
  }
  return runs;
}

std::vector<std::vector<double>> CrossLogLoss(const core::Experience& heldout, const core::LearnedSystem& system) {
  std::vector<const core::CategoricalModel*> models;
  for (const auto& module : system.modules) models.push_back(module.opponent.get());
  return CrossLogLoss(heldout, models);
}

std::vector<std::vector<double>> CrossLogLoss(const core::Experience& heldout,
                                              std::span<const core::CategoricalModel* const> models) {
  const int M = static_cast<int>(models.size());
  if (heldout.Modules() != M) throw std::invalid_argument("CrossLogLoss: held-out data and system differ in modules");
  std::vector<std::vector<double>> L(static_cast<std::size_t>(M), std::vector<double>(static_cast<std::size_t>(M)));
  for (int j = 0; j < M; ++j) {
    const core::TransitionCounts& n = heldout.Opponent(j);
    const double total = static_cast<double>(n.Total());
    for (int i = 0; i < M; ++i) {
      const core::CategoricalModel& model = *models[static_cast<std::size_t>(i)];
      if (model.Contexts() != n.Contexts() || model.Cells() != n.Cells() || model.Actions() != n.Actions()) {
        throw std::invalid_argument("CrossLogLoss: a model's shape differs from the held-out counts'");
      }
      double loss = 0.0;
      for (int x = 0; x < n.Contexts(); ++x) {
        for (int a = 0; a < n.Actions(); ++a) {
          if (n.RowTotal(x, a) == 0) continue;
          for (int x1 = 0; x1 < n.Cells(); ++x1) {
            const std::uint32_t k = n.At(x, a, x1);
            if (k > 0) loss -= k * std::log(model.Prob(x, a, x1));
          }
        }
      }
      L[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          total > 0 ? loss / total : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return L;
}

}  // namespace mmrl::bench
