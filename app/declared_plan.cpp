#include "app/declared_plan.h"

#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/experiment/stages.h"

namespace mmrl::app {

std::vector<DeclaredPoint> DeclaredPoints(const bench::ResultStore& store) {
  const bench::RunIdentity& id = store.Identity();
  // The stored dump as key=value overrides of the defaults; a retired line reads as its replacement.
  std::vector<std::string> dump;
  std::istringstream in(id.config_dump);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    for (const auto& r : bench::ExperimentConfig::Retired()) {
      if (line == r.line) line = r.replacement;
    }
    const auto colon = line.find(": ");
    if (colon == std::string::npos) {
      throw bench::StoreError(fmt::format("{}: run '{}': a stored config line is not 'key: value': '{}'", store.Path(),
                                          id.name, line.substr(0, 80)));
    }
    dump.push_back(line.substr(0, colon) + "=" + line.substr(colon + 2));
  }
  std::vector<DeclaredPoint> out;
  for (const auto& p : store.Points()) {
    std::vector<std::string> overrides = dump;
    overrides.insert(overrides.end(), p.overrides.begin(), p.overrides.end());
    try {
      out.push_back({p.index, bench::ParseExperimentConfig("", "the stored config", overrides)});
    } catch (const std::exception& e) {
      throw bench::StoreError(
          fmt::format("{}: run '{}', point {}: this build cannot read the stored config ({}), so "
                      "cannot tell what the run declared",
                      store.Path(), id.name, p.index, e.what()));
    }
  }
  return out;
}

std::vector<std::string> MissingUnits(const bench::ResultStore& store, std::size_t limit) {
  std::vector<std::string> missing;
  std::size_t more = 0;
  const auto add = [&](std::string what) {
    if (missing.size() < limit)
      missing.push_back(std::move(what));
    else
      ++more;
  };
  const std::vector<DeclaredPoint> points = DeclaredPoints(store);
  const auto info = store.ReadRunInfo();
  if (const auto at = info.find("points"); at != info.end() && std::to_string(points.size()) != at->second)
    add(fmt::format("{} of {} points recorded", points.size(), at->second));
  if (points.empty()) add("no point recorded");
  // The stored units: (point, learning seed, agent) -> contiguous trials.
  std::map<std::tuple<int, int, std::string>, int> done;
  for (const auto& c : store.TrialCounts()) done[{c.point, c.learn_seed, c.agent}] = c.done;
  for (const auto& p : points) {
    const bench::ExperimentConfig& c = p.config;
    for (int k = 0; k < c.learn.seeds; ++k) {
      bool any = false;
      for (const auto& agent : c.eval.agents) any |= done.count({p.index, k, agent}) > 0;
      if (!any) {
        add(fmt::format("point {} learning seed {}: none of its {} agents stored", p.index, k, c.eval.agents.size()));
        continue;
      }
      for (const auto& agent : c.eval.agents) {
        const auto at = done.find({p.index, k, agent});
        if (at == done.end()) {
          add(fmt::format("point {} learning seed {} agent {}: not stored", p.index, k, agent));
          continue;
        }
        int needed = c.eval.trials;
        if (bench::Adaptive(c, agent)) {  // complete with the trials its stop names (written before them)
          const auto stop = store.ReadStop(p.index, k, agent);
          if (!stop) {
            add(fmt::format("point {} learning seed {} agent {}: its adaptive stop is not stored", p.index, k, agent));
            continue;
          }
          needed = static_cast<int>(stop->trials);
        }
        const int n = at->second;
        if (n >= needed) continue;
        // The rows stored may go past a gap: say how many are there, and where the first is missing.
        const int stored = store.StoredTrials(p.index, k, agent);
        std::string gap = fmt::format("point {} learning seed {} agent {}: {} of {} trials stored", p.index, k, agent,
                                      std::min(stored, needed), needed);
        if (stored > n) gap += fmt::format(" (trial {} missing)", n);
        add(std::move(gap));
      }
    }
  }
  if (missing.empty() && !store.Ended()) add("every unit is stored but the run's end was not recorded");
  if (more > 0) missing.push_back(fmt::format("and {} more", more));
  return missing;
}

std::string Unfinished(const bench::ResultStore& store) {
  std::string out;
  for (const auto& m : MissingUnits(store)) out += (out.empty() ? "" : "; ") + m;
  return out;
}

}  // namespace mmrl::app
