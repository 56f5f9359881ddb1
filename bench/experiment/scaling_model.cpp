#include "bench/experiment/scaling_model.h"

#include <algorithm>
#include <map>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>

namespace mmrl::bench {
namespace {

// The units by what finds them.
struct Index {
  std::map<int, std::vector<int>> explores;           // seed -> explore units
  std::map<std::pair<int, std::string>, int> learns;  // (seed, learn key) -> learn unit
  // (seed, agent, learn key) -> eval units by first point
  std::map<std::tuple<int, std::string, std::string>, std::map<int, int>> evals;
  std::map<int, std::string> learn_key_of_point;  // from the units first seen there
};

Index Build(const std::vector<ModelUnit>& units, const SweepShape& shape) {
  Index ix;
  for (int i = 0; i < static_cast<int>(units.size()); ++i) {
    const ModelUnit& u = units[static_cast<std::size_t>(i)];
    if (u.stage == Stage::kExplore) ix.explores[u.learn_seed].push_back(i);
    if (u.stage == Stage::kLearn) ix.learns[{u.learn_seed, u.learn_key}] = i;
    if (u.stage == Stage::kEvaluate) {
      ix.evals[{u.learn_seed, u.agent, u.learn_key}][u.point] = i;
      ix.learn_key_of_point.emplace(u.point, u.learn_key);
    }
  }
  std::string last;
  for (int p = 0; p < shape.points; ++p) {  // a point all of whose units were shared: its predecessor's
    auto it = ix.learn_key_of_point.find(p);
    if (it == ix.learn_key_of_point.end())
      ix.learn_key_of_point[p] = last;
    else
      last = it->second;
  }
  return ix;
}

// Rank 0's server: requests are served one at a time, each in the first free stretch at or after
// its arrival (requests are simulated rank by rank, not in arrival order, so the queue is a
// calendar of busy stretches rather than a FIFO).
struct Server {
  std::map<double, double> busy_until;  // start -> end of busy stretches, disjoint, merged when touching
  double busy = 0;
  long requests = 0;
  double Place(double arrive, double service) {
    double start = arrive;
    auto it = busy_until.upper_bound(start);
    if (it != busy_until.begin()) {
      auto prev = std::prev(it);
      if (prev->second > start) start = prev->second;
    }
    while (it != busy_until.end() && it->first < start + service) {
      start = std::max(start, it->second);
      ++it;
    }
    const double end = start + service;
    // Insert [start, end) and merge with touching neighbours.
    auto next = busy_until.lower_bound(start);
    double s0 = start, e0 = end;
    if (next != busy_until.begin()) {
      auto prev = std::prev(next);
      if (prev->second >= s0) {
        s0 = prev->first;
        e0 = std::max(e0, prev->second);
        busy_until.erase(prev);
      }
    }
    next = busy_until.lower_bound(s0);
    while (next != busy_until.end() && next->first <= e0) {
      e0 = std::max(e0, next->second);
      next = busy_until.erase(next);
    }
    busy_until[s0] = e0;
    return end;
  }
  // A request sent at `t` that takes `service`: the time its reply is back.
  double Call(double t, double service, double latency, bool local) {
    busy += service;
    ++requests;
    return Place(t + (local ? 0 : latency), service) + (local ? 0 : latency);
  }
};

struct Done {
  double start = -1, end = -1;  // claimed at start (when >= 0); finished (stored) at end (when >= 0)
};

ScalingPoint Simulate(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& c, int ranks) {
  const Index ix = Build(units, shape);
  Server server;
  std::vector<Done> done(units.size());
  std::vector<int> owner(units.size(), -1);
  std::set<std::pair<int, std::string>> learned_on;  // (rank, "seed key") learned there
  std::map<std::pair<int, std::string>, int> learn_owner;
  long learned = 0;
  const double msg = 200;  // bytes of a request without trials

  // Each rank's walk: its explorations, then every (seed, point).
  struct Rank {
    double t = 0;
    int phase = 0;  // 0: explore pass, 1: main walk, 2: done
    int step = 0;   // index within the phase
  };
  std::vector<Rank> rs(static_cast<std::size_t>(ranks));
  auto first_seed = [&](int r) {
    return shape.seeds > 0 ? static_cast<int>(static_cast<long>(r) * shape.seeds / ranks) % shape.seeds : 0;
  };
  std::vector<std::vector<int>> explore_walk(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    for (int s = 0; s < shape.seeds; ++s) {
      const int k = (first_seed(r) + s) % shape.seeds;
      if (auto it = ix.explores.find(k); it != ix.explores.end()) {
        for (const int u : it->second) explore_walk[static_cast<std::size_t>(r)].push_back(u);
      }
    }
  }
  using Event = std::pair<double, int>;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> queue;
  for (int r = 0; r < ranks; ++r) queue.push({0.0, r});
  double end = 0;
  auto transfer = [&](double bytes) { return bytes / c.bandwidth; };

  // When rank r (at time t) needs the learned system (k, key): the time it has it.
  auto learn = [&](int r, double t, int k, const std::string& key) {
    const std::string id = std::to_string(k) + " " + key;
    if (learned_on.count({r, id})) return t;
    double ready = t;
    if (auto it = ix.explores.find(k); it != ix.explores.end()) {
      for (const int e : it->second) {
        if (owner[static_cast<std::size_t>(e)] == r) continue;  // explored here: in memory
        ready = std::max(ready, done[static_cast<std::size_t>(e)].end);
        ready =
            server.Call(ready, c.blob_byte * c.blob_bytes, c.latency, r == 0) + (r == 0 ? 0 : transfer(c.blob_bytes));
      }
    }
    const auto l = ix.learns.find({k, key});
    learned_on.insert({r, id});
    ++learned;
    return ready + (l == ix.learns.end() ? 0.0 : units[static_cast<std::size_t>(l->second)].seconds);
  };

  while (!queue.empty()) {
    auto [t, r] = queue.top();
    queue.pop();
    Rank& rank = rs[static_cast<std::size_t>(r)];
    const bool local = r == 0;
    if (rank.phase == 0) {
      const auto& walk = explore_walk[static_cast<std::size_t>(r)];
      if (rank.step >= static_cast<int>(walk.size())) {
        rank.phase = 1, rank.step = 0;
        queue.push({t, r});
        continue;
      }
      const int u = walk[static_cast<std::size_t>(rank.step++)];
      t = server.Call(t, c.claim, c.latency, local);
      if (owner[static_cast<std::size_t>(u)] < 0) {
        owner[static_cast<std::size_t>(u)] = r;
        done[static_cast<std::size_t>(u)].start = t;
        t += units[static_cast<std::size_t>(u)].seconds;
        t = server.Call(t + (local ? 0 : transfer(c.blob_bytes)), c.blob_byte * c.blob_bytes, c.latency, local);
        done[static_cast<std::size_t>(u)].end = t;
      }
      queue.push({t, r});
      continue;
    }
    if (rank.phase == 1) {
      const int slots =
          static_cast<int>(shape.agents.size()) + 1;  // the point's reads and its learning record, then each agent
      const int visits = shape.seeds * shape.points * slots;
      if (rank.step >= visits) {
        rank.phase = 2;
        end = std::max(end, t);
        continue;
      }
      const int visit = rank.step / slots, slot = rank.step % slots;
      const int k = (first_seed(r) + visit / shape.points) % shape.seeds, p = visit % shape.points;
      const std::string key = ix.learn_key_of_point.count(p) ? ix.learn_key_of_point.at(p) : "";
      if (slot == 0) {
        // Explorations of seed k not yet finished: wait (as AwaitBlob polls).
        bool wait = false;
        double until = t;
        if (auto it = ix.explores.find(k); it != ix.explores.end()) {
          for (const int e : it->second) {
            const Done& d = done[static_cast<std::size_t>(e)];
            if (d.end < 0) {
              wait = true;
              until = std::max(until, d.start >= 0 ? d.start + units[static_cast<std::size_t>(e)].seconds : t + 0.05);
            }
          }
        }
        if (wait) {
          queue.push({std::max(until, t + 1e-6), r});
          continue;
        }
        // Reads: every agent's unit and the seed's record; the learned system's record is stored
        // for every point by the rank that claims it.
        for (std::size_t a = 0; a <= shape.agents.size(); ++a) t = server.Call(t, c.read_miss, c.latency, local);
        t = server.Call(t, c.claim, c.latency, local);
        const auto lo = learn_owner.emplace(std::make_pair(k, key), r).first;
        if (lo->second == r) {
          t = learn(r, t, k, key);
          t = server.Call(t, c.write_unit, c.latency, local);
        }
        ++rank.step;
        queue.push({t, r});
        continue;
      }
      ++rank.step;
      const std::string& agent = shape.agents[static_cast<std::size_t>(slot - 1)];
      const auto group = ix.evals.find({k, agent, key});
      auto it = group == ix.evals.end() ? std::map<int, int>::const_iterator{} : group->second.upper_bound(p);
      if (group == ix.evals.end() || it == group->second.begin()) {
        queue.push({t, r});
        continue;
      }
      const int u = std::prev(it)->second;
      const ModelUnit& unit = units[static_cast<std::size_t>(u)];
      const double bytes = msg + c.bytes_per_trial * static_cast<double>(unit.trials);
      const double write = c.write_unit + c.write_trial * static_cast<double>(unit.trials);
      if (owner[static_cast<std::size_t>(u)] == r) {  // shared with an earlier point: stored again for this one
        t = server.Call(t + (local ? 0 : transfer(bytes)), write, c.latency, local);
      } else {
        t = server.Call(t, c.claim, c.latency, local);
        if (owner[static_cast<std::size_t>(u)] < 0) {
          owner[static_cast<std::size_t>(u)] = r;
          done[static_cast<std::size_t>(u)].start = t;
          t = learn(r, t, k, key);
          if (unit.adaptive && !shape.baseline.empty()) {  // the baseline's trials, once stored
            const auto b = ix.evals.find({k, shape.baseline, key});
            if (b != ix.evals.end() && b->second.upper_bound(p) != b->second.begin()) {
              const int bu = std::prev(b->second.upper_bound(p))->second;
              if (owner[static_cast<std::size_t>(bu)] != r) {
                const double ready = std::max(t, done[static_cast<std::size_t>(bu)].end);
                t = server.Call(
                    ready, c.read_unit + c.read_trial * static_cast<double>(units[static_cast<std::size_t>(bu)].trials),
                    c.latency, local);
              }
            }
          }
          t += unit.seconds;
          t = server.Call(t + (local ? 0 : transfer(bytes)), write, c.latency, local);
          done[static_cast<std::size_t>(u)].end = t;
        }
      }
      queue.push({t, r});
    }
  }
  ScalingPoint out;
  out.ranks = ranks;
  out.wall = end;
  out.server_busy = end > 0 ? server.busy / end : 0;
  out.learned = learned;
  out.requests = server.requests;
  double work = 0;
  // Per seed: its longest exploration, then its longest learning, then its longest evaluation
  // (a learned system waits for the seed's explorations; an evaluation for its system).
  std::map<int, double> explore, learn_most, longest;
  for (const auto& u : units) {
    work += u.seconds;
    double& slot = u.stage == Stage::kExplore ? explore[u.learn_seed]
                   : u.stage == Stage::kLearn ? learn_most[u.learn_seed]
                                              : longest[u.learn_seed];
    slot = std::max(slot, u.seconds);
  }
  for (const auto& [k, e] : explore) out.critical_path = std::max(out.critical_path, e + learn_most[k] + longest[k]);
  out.work_bound = work / ranks;
  const double bound = std::max({out.work_bound, out.critical_path, server.busy});
  out.limit = bound == server.busy ? "server" : bound == out.critical_path ? "critical path" : "work";
  return out;
}

}  // namespace

std::vector<ScalingPoint> PredictScaling(const std::vector<ModelUnit>& units, const SweepShape& shape,
                                         const ServerCosts& costs, const std::vector<int>& ranks) {
  if (shape.points < 1 || shape.seeds < 1)
    throw std::invalid_argument("scaling: the store holds no sweep points or seeds");
  std::vector<ScalingPoint> out;
  const double one = Simulate(units, shape, costs, 1).wall;
  for (const int r : ranks) {
    if (r < 1) throw std::invalid_argument("scaling: rank counts must be >= 1");
    ScalingPoint p = Simulate(units, shape, costs, r);
    p.efficiency = p.wall > 0 ? one / (r * p.wall) : 0;
    out.push_back(p);
  }
  return out;
}

}  // namespace mmrl::bench
