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

// One replay of a sweep's units on `ranks` ranks: every rank's walk (its explorations, then every
// (seed, point) in turn) as events in time order, claims and writes served by rank 0's server.
class Simulation {
 public:
  Simulation(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& c, int ranks)
      : units_(units),
        shape_(shape),
        c_(c),
        ranks_(ranks),
        ix_(Build(units, shape)),
        done_(units.size()),
        owner_(units.size(), -1),
        rs_(static_cast<std::size_t>(ranks)),
        explore_walk_(static_cast<std::size_t>(ranks)) {
    for (int r = 0; r < ranks; ++r) {
      for (int s = 0; s < shape.seeds; ++s) {
        const int k = (FirstSeed(r) + s) % shape.seeds;
        if (auto it = ix_.explores.find(k); it != ix_.explores.end()) {
          for (const int u : it->second) explore_walk_[static_cast<std::size_t>(r)].push_back(u);
        }
      }
    }
  }

  ScalingPoint Run() {
    for (int r = 0; r < ranks_; ++r) queue_.push({0.0, r});
    while (!queue_.empty()) {
      auto [t, r] = queue_.top();
      queue_.pop();
      Rank& rank = rs_[static_cast<std::size_t>(r)];
      if (rank.phase == 0) {
        ExploreStep(r, t, rank);
      } else if (rank.phase == 1) {
        WalkStep(r, t, rank);
      }
    }
    return Result();
  }

 private:
  struct Rank {
    double t = 0;
    int phase = 0;  // 0: explore pass, 1: main walk, 2: done
    int step = 0;   // index within the phase
  };
  struct Done {
    double start = -1, end = -1;  // claimed at start (when >= 0); finished (stored) at end (when >= 0)
  };
  static constexpr double kMessageBytes = 200;  // a request without trials

  int FirstSeed(int r) const {
    return shape_.seeds > 0 ? static_cast<int>(static_cast<long>(r) * shape_.seeds / ranks_) % shape_.seeds : 0;
  }
  double Transfer(double bytes) const { return bytes / c_.bandwidth; }
  Done& DoneOf(int u) { return done_[static_cast<std::size_t>(u)]; }
  int& OwnerOf(int u) { return owner_[static_cast<std::size_t>(u)]; }
  const ModelUnit& Unit(int u) const { return units_[static_cast<std::size_t>(u)]; }

  // When rank r (at time t) needs the learned system (k, key): the time it has it.
  double Learn(int r, double t, int k, const std::string& key) {
    const std::string id = std::to_string(k) + " " + key;
    if (learned_on_.count({r, id})) return t;
    double ready = t;
    if (auto it = ix_.explores.find(k); it != ix_.explores.end()) {
      for (const int e : it->second) {
        if (OwnerOf(e) == r) continue;  // explored here: in memory
        ready = std::max(ready, DoneOf(e).end);
        ready = server_.Call(ready, c_.blob_byte * c_.blob_bytes, c_.latency, r == 0) +
                (r == 0 ? 0 : Transfer(c_.blob_bytes));
      }
    }
    const auto l = ix_.learns.find({k, key});
    learned_on_.insert({r, id});
    ++learned_;
    return ready + (l == ix_.learns.end() ? 0.0 : Unit(l->second).seconds);
  }

  // The explore pass: claims and runs the rank's explorations in turn.
  void ExploreStep(int r, double t, Rank& rank) {
    const bool local = r == 0;
    const auto& walk = explore_walk_[static_cast<std::size_t>(r)];
    if (rank.step >= static_cast<int>(walk.size())) {
      rank.phase = 1, rank.step = 0;
      queue_.push({t, r});
      return;
    }
    const int u = walk[static_cast<std::size_t>(rank.step++)];
    t = server_.Call(t, c_.claim, c_.latency, local);
    if (OwnerOf(u) < 0) {
      OwnerOf(u) = r;
      DoneOf(u).start = t;
      t += Unit(u).seconds;
      t = server_.Call(t + (local ? 0 : Transfer(c_.blob_bytes)), c_.blob_byte * c_.blob_bytes, c_.latency, local);
      DoneOf(u).end = t;
    }
    queue_.push({t, r});
  }

  // The main walk: for every (seed, point), its reads and learning record (slot 0), then each agent.
  void WalkStep(int r, double t, Rank& rank) {
    const int slots = static_cast<int>(shape_.agents.size()) + 1;
    const int visits = shape_.seeds * shape_.points * slots;
    if (rank.step >= visits) {
      rank.phase = 2;
      end_ = std::max(end_, t);
      return;
    }
    const int visit = rank.step / slots, slot = rank.step % slots;
    const int k = (FirstSeed(r) + visit / shape_.points) % shape_.seeds, p = visit % shape_.points;
    const std::string key = ix_.learn_key_of_point.count(p) ? ix_.learn_key_of_point.at(p) : "";
    if (slot == 0) {
      VisitPoint(r, t, rank, k, key);
    } else {
      ++rank.step;
      queue_.push({Evaluate(r, t, k, p, key, shape_.agents[static_cast<std::size_t>(slot - 1)]), r});
    }
  }

  // Slot 0 of (seed k, a point): wait for the seed's explorations (as AwaitBlob polls), read the
  // point's units, and learn the system when this rank claims it.
  void VisitPoint(int r, double t, Rank& rank, int k, const std::string& key) {
    const bool local = r == 0;
    bool wait = false;
    double until = t;
    if (auto it = ix_.explores.find(k); it != ix_.explores.end()) {
      for (const int e : it->second) {
        const Done& d = DoneOf(e);
        if (d.end < 0) {
          wait = true;
          until = std::max(until, d.start >= 0 ? d.start + Unit(e).seconds : t + 0.05);
        }
      }
    }
    if (wait) {
      queue_.push({std::max(until, t + 1e-6), r});
      return;
    }
    // Reads: every agent's unit and the seed's record; the learned system's record is stored for
    // every point by the rank that claims it.
    for (std::size_t a = 0; a <= shape_.agents.size(); ++a) t = server_.Call(t, c_.read_miss, c_.latency, local);
    t = server_.Call(t, c_.claim, c_.latency, local);
    const auto lo = learn_owner_.emplace(std::make_pair(k, key), r).first;
    if (lo->second == r) {
      t = Learn(r, t, k, key);
      t = server_.Call(t, c_.write_unit, c_.latency, local);
    }
    ++rank.step;
    queue_.push({t, r});
  }

  // Agent `agent` of (seed k, point p): claims and runs its unit (after the learned system and, for
  // an adaptive unit, the baseline's trials), or stores again a unit shared with an earlier point.
  double Evaluate(int r, double t, int k, int p, const std::string& key, const std::string& agent) {
    const bool local = r == 0;
    const auto group = ix_.evals.find({k, agent, key});
    if (group == ix_.evals.end()) return t;
    const auto it = group->second.upper_bound(p);
    if (it == group->second.begin()) return t;
    const int u = std::prev(it)->second;
    const ModelUnit& unit = Unit(u);
    const double bytes = kMessageBytes + c_.bytes_per_trial * static_cast<double>(unit.trials);
    const double write = c_.write_unit + c_.write_trial * static_cast<double>(unit.trials);
    if (OwnerOf(u) == r) {  // shared with an earlier point: stored again for this one
      return server_.Call(t + (local ? 0 : Transfer(bytes)), write, c_.latency, local);
    }
    t = server_.Call(t, c_.claim, c_.latency, local);
    if (OwnerOf(u) >= 0) return t;
    OwnerOf(u) = r;
    DoneOf(u).start = t;
    t = Learn(r, t, k, key);
    if (unit.adaptive && !shape_.baseline.empty()) {  // the baseline's trials, once stored
      const auto b = ix_.evals.find({k, shape_.baseline, key});
      if (b != ix_.evals.end() && b->second.upper_bound(p) != b->second.begin()) {
        const int bu = std::prev(b->second.upper_bound(p))->second;
        if (OwnerOf(bu) != r) {
          const double ready = std::max(t, DoneOf(bu).end);
          t = server_.Call(ready, c_.read_unit + c_.read_trial * static_cast<double>(Unit(bu).trials), c_.latency,
                           local);
        }
      }
    }
    t += unit.seconds;
    t = server_.Call(t + (local ? 0 : Transfer(bytes)), write, c_.latency, local);
    DoneOf(u).end = t;
    return t;
  }

  // The wall, the server's load, and the bounds: work over the ranks, and the critical path (per
  // seed: its longest exploration, then its longest learning, then its longest evaluation).
  ScalingPoint Result() const {
    ScalingPoint out;
    out.ranks = ranks_;
    out.wall = end_;
    out.server_busy = end_ > 0 ? server_.busy / end_ : 0;
    out.learned = learned_;
    out.requests = server_.requests;
    double work = 0;
    std::map<int, double> explore, learn_most, longest;
    for (const auto& u : units_) {
      work += u.seconds;
      double& slot = u.stage == Stage::kExplore ? explore[u.learn_seed]
                     : u.stage == Stage::kLearn ? learn_most[u.learn_seed]
                                                : longest[u.learn_seed];
      slot = std::max(slot, u.seconds);
    }
    for (const auto& [k, e] : explore) out.critical_path = std::max(out.critical_path, e + learn_most[k] + longest[k]);
    out.work_bound = work / ranks_;
    const double bound = std::max({out.work_bound, out.critical_path, server_.busy});
    out.limit = bound == server_.busy ? "server" : bound == out.critical_path ? "critical path" : "work";
    return out;
  }

  const std::vector<ModelUnit>& units_;
  const SweepShape& shape_;
  const ServerCosts& c_;
  const int ranks_;
  const Index ix_;
  Server server_;
  std::vector<Done> done_;
  std::vector<int> owner_;
  std::set<std::pair<int, std::string>> learned_on_;  // (rank, "seed key") learned there
  std::map<std::pair<int, std::string>, int> learn_owner_;
  long learned_ = 0;
  std::vector<Rank> rs_;
  std::vector<std::vector<int>> explore_walk_;
  using Event = std::pair<double, int>;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> queue_;
  double end_ = 0;
};

ScalingPoint Simulate(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& c, int ranks) {
  return Simulation(units, shape, c, ranks).Run();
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
