#include "bench/experiment/scaling_model.h"

#include "bench/experiment/unit_queue.h"

#include <algorithm>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>

namespace mmrl::bench {
namespace {

// The units in plan order (per seed, per point: exploration, learned system, agents in evaluation
// order), with what the queue and the replay need of each.
struct Plan {
  std::vector<int> order;          // unit indices in plan order
  std::vector<QueuedUnit> queued;  // by position in `order`
  std::vector<int> stores;         // by unit: the points whose rows it stores (an evaluation or a learned system)
  std::map<int, std::vector<int>> explores;  // seed -> its exploration units
  std::vector<int> learn_of_system;          // system -> its learn unit (-1 when none was recorded)
  std::vector<int> seed_of_system;
  std::vector<int> explore_of_system;  // system -> the exploration it is learned from (-1 when none)
  std::map<std::tuple<int, std::string, std::string>, std::map<int, int>>
      evals;  // (seed, agent, learn key) -> first point -> unit
};

Plan Build(const std::vector<ModelUnit>& units, const SweepShape& shape) {
  Plan plan;
  std::map<int, std::string> key_of_point;  // from the units first seen there
  for (int i = 0; i < static_cast<int>(units.size()); ++i) {
    const ModelUnit& u = units[static_cast<std::size_t>(i)];
    if (u.stage == Stage::kExplore) plan.explores[u.learn_seed].push_back(i);
    if (u.stage == Stage::kEvaluate) {
      plan.evals[{u.learn_seed, u.agent, u.learn_key}][u.point] = i;
      key_of_point.emplace(u.point, u.learn_key);
    }
    if (u.stage == Stage::kLearn) key_of_point.emplace(u.point, u.learn_key);
  }
  std::string last;
  for (int p = 0; p < shape.points; ++p) {  // a point all of whose units were shared: its predecessor's
    auto it = key_of_point.find(p);
    if (it == key_of_point.end())
      key_of_point[p] = last;
    else
      last = it->second;
  }
  auto rank_of = [&](const ModelUnit& u) {
    if (u.stage != Stage::kEvaluate) return u.stage == Stage::kExplore ? 0 : 1;
    const auto at = std::find(shape.agents.begin(), shape.agents.end(), u.agent);
    return 2 + static_cast<int>(at - shape.agents.begin());
  };
  plan.order.resize(units.size());
  for (std::size_t i = 0; i < units.size(); ++i) plan.order[i] = static_cast<int>(i);
  std::stable_sort(plan.order.begin(), plan.order.end(), [&](int a, int b) {
    const ModelUnit &x = units[static_cast<std::size_t>(a)], &y = units[static_cast<std::size_t>(b)];
    return std::make_tuple(x.learn_seed, x.point, rank_of(x)) < std::make_tuple(y.learn_seed, y.point, rank_of(y));
  });
  std::map<std::pair<int, std::string>, int> systems;
  std::map<int, int> last_explore;  // seed -> its exploration met last in plan order (before its systems)
  plan.stores.assign(units.size(), 1);
  for (const int i : plan.order) {
    const ModelUnit& u = units[static_cast<std::size_t>(i)];
    if (u.stage == Stage::kExplore) last_explore[u.learn_seed] = i;
    int system = -1;
    if (u.stage != Stage::kExplore) {
      const auto [it, fresh] =
          systems.emplace(std::make_pair(u.learn_seed, u.learn_key), static_cast<int>(systems.size()));
      system = it->second;
      if (fresh) {
        plan.learn_of_system.push_back(-1);
        plan.seed_of_system.push_back(u.learn_seed);
        const auto e = last_explore.find(u.learn_seed);
        plan.explore_of_system.push_back(e == last_explore.end() ? -1 : e->second);
      }
      if (u.stage == Stage::kLearn) plan.learn_of_system[static_cast<std::size_t>(system)] = i;
    }
    plan.queued.push_back({u.stage == Stage::kExplore, system});
    int& n = plan.stores[static_cast<std::size_t>(i)];
    if (u.stage == Stage::kLearn) {  // a record per point of its learn key
      n = 0;
      for (const auto& [p, key] : key_of_point) n += key == u.learn_key;
    } else if (u.stage == Stage::kEvaluate) {  // the points up to the next unit of the same agent and system
      const auto& group = plan.evals.at({u.learn_seed, u.agent, u.learn_key});
      const auto next = group.upper_bound(u.point);
      const int until = next == group.end() ? shape.points : next->first;
      n = 0;
      for (int p = u.point; p < until; ++p) n += key_of_point[p] == u.learn_key;
    }
    n = std::max(n, 1);
  }
  return plan;
}

// Rank 0's server: requests are served one at a time, each in the first free stretch at or after
// its arrival (requests are simulated rank by rank, not in arrival order, so the queue is a
// calendar of busy stretches rather than a FIFO).
struct Server {
  std::map<double, double> busy_until;  // start -> end of busy stretches, disjoint, merged when touching
  double busy = 0;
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
  // A request arriving at `arrive` that takes `service`: when rank 0 is done with it.
  double Serve(double arrive, double service) {
    busy += service;
    return Place(arrive, service);
  }
};

// One replay of a sweep's units on `ranks` ranks: each rank asks the queue for a unit, runs it and
// asks again. Events run in time order, so a hand-out is decided when its request arrives.
class Simulation {
 public:
  Simulation(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& c, int ranks)
      : units_(units),
        shape_(shape),
        c_(c),
        plan_(Build(units, shape)),
        queue_(plan_.queued, std::vector<bool>(plan_.queued.size(), true), ranks),
        end_of_(units.size(), -1.0),
        ran_on_(units.size(), -1),
        learned_on_(static_cast<std::size_t>(ranks)),
        ranks_(ranks) {}

  ScalingPoint Run() {
    for (int r = 0; r < ranks_; ++r) events_.push({0.0, r});
    while (!events_.empty()) {
      const auto [t, r] = events_.top();
      events_.pop();
      Step(r, t);
    }
    commits_ += batched_ > 0;  // the last batch, committed when the run ends
    return Result();
  }

 private:
  static constexpr double kMessageBytes = 200;  // a request without trials

  const ModelUnit& Unit(int u) const { return units_[static_cast<std::size_t>(u)]; }

  // A request from rank r sent at t (its bytes on the wire first), taking `service` of rank 0's
  // time: when rank 0 is done with it. Rank 0's own calls are local: no message, no latency.
  double Served(int r, double t, double service, double bytes) {
    const bool local = r == 0;
    if (!local) {
      ++requests_;
      remote_busy_ += service;
    }
    return server_.Serve(t + (local ? 0 : c_.latency + bytes / c_.bandwidth), service);
  }

  // A request with a reply: when the reply is back.
  double Call(int r, double t, double service, double bytes) {
    return Served(r, t, service, bytes) + (r == 0 ? 0 : c_.latency);
  }

  // A write, which gets no reply: its service, plus the batch's commit when the batch fills or has
  // been open too long. Returns when the rank goes on (once sent; rank 0: once stored), and sets
  // `stored` to when it is stored.
  double Write(int r, double t, double service, double bytes, double* stored = nullptr) {
    ++writes_;
    if (ranks_ == 1) {  // a plain process: the write is committed on its own
      ++commits_;
      service += std::max(c_.alone, c_.write_unit) - c_.write_unit;
    } else if (c_.batch_units <= 1) {
      ++commits_;
      service += c_.commit;
    } else {
      if (batched_ == 0) batch_open_ = t;
      if (++batched_ >= c_.batch_units || t - batch_open_ >= c_.batch_seconds) {
        ++commits_;
        batched_ = 0;
        service += c_.commit;
      }
    }
    const double done = Served(r, t, service, bytes);
    if (stored) *stored = done;
    return r == 0 ? done : t + bytes / c_.bandwidth;
  }

  // Rank r's `seconds` of work started at t. Rank 0's server runs on its worker's cores (mpirun
  // binds the rank to them): the time it spends serving the others, so far a fraction of the run,
  // slows rank 0's own units by as much.
  double Work(int r, double t, double seconds) const {
    if (r != 0 || ranks_ == 1 || t <= 0) return seconds;
    return seconds * (1.0 + std::min(1.0, remote_busy_ / t));
  }

  // A wait for unit u (sent at t): answered when u is stored, or at once when it is.
  double Await(int r, double t, int u, double service, double bytes_back) {
    const double asked = Call(r, t, service, 0);
    const double stored = end_of_[static_cast<std::size_t>(u)] + (r == 0 ? 0 : c_.latency);
    return std::max(asked, stored) + (r == 0 ? 0 : bytes_back / c_.bandwidth);
  }

  // Rank r, at t, needs system s's exploration: unless it ran it, fetched (a wait for the held-out
  // part, then the fitted part), once each time a system is learned here.
  double Obtain(int r, double t, int s) {
    const int e = plan_.explore_of_system[static_cast<std::size_t>(s)];
    if (e < 0 || ran_on_[static_cast<std::size_t>(e)] == r) return t;
    t = Await(r, t, e, c_.blob_byte * c_.blob_bytes / 2, c_.blob_bytes / 2);
    return Call(r, t, c_.blob_byte * c_.blob_bytes / 2, 0) + (r == 0 ? 0 : c_.blob_bytes / 2 / c_.bandwidth);
  }

  // Rank r has system s learned by t (learning it itself, and recording the unit, the first time).
  double Learned(int r, double t, int s) {
    auto& held = learned_on_[static_cast<std::size_t>(r)];
    if (held.count(s)) return t;
    held.insert(s);
    ++learned_;
    t = Obtain(r, t, s);
    const int l = plan_.learn_of_system[static_cast<std::size_t>(s)];
    t += Work(r, t, l >= 0 ? Unit(l).seconds : 0.0);
    return Write(r, t, c_.write_unit, kMessageBytes);  // the unit's row
  }

  void Step(int r, double t) {
    t = Call(r, t, c_.next, kMessageBytes);
    const std::optional<int> next = queue_.Next(r);
    if (!next) {
      if (r != 0) ++requests_;  // its counts, sent to rank 0 when done
      end_ = std::max(end_, t);
      return;
    }
    const int u = plan_.order[static_cast<std::size_t>(*next)];
    const ModelUnit& unit = Unit(u);
    const int s = plan_.queued[static_cast<std::size_t>(*next)].system;
    const int stores = plan_.stores[static_cast<std::size_t>(u)];
    ran_on_[static_cast<std::size_t>(u)] = r;
    if (unit.stage == Stage::kExplore) {
      t += Work(r, t, unit.seconds);
      double stored = t;
      for (int part = 0; part < 2; ++part)  // fitted, then held-out (the marker a wait looks for)
        t = Write(r, t, c_.blob_byte * c_.blob_bytes / 2, c_.blob_bytes / 2, &stored);
      end_of_[static_cast<std::size_t>(u)] = stored;
      t = Write(r, t, c_.write_unit, kMessageBytes);
    } else if (unit.stage == Stage::kLearn) {
      t = Learned(r, t, s);
      double stored = t;
      for (int p = 0; p < stores; ++p) t = Write(r, t, c_.write_unit, kMessageBytes, &stored);  // its record per point
      end_of_[static_cast<std::size_t>(u)] = stored;
    } else {
      t = Learned(r, t, s);
      if (unit.adaptive && !shape_.baseline.empty()) {  // the baseline's trials, once stored
        const auto b = plan_.evals.find({unit.learn_seed, shape_.baseline, unit.learn_key});
        if (b != plan_.evals.end() && b->second.upper_bound(unit.point) != b->second.begin()) {
          const int bu = std::prev(b->second.upper_bound(unit.point))->second;
          if (ran_on_[static_cast<std::size_t>(bu)] != r) {
            const double trials = static_cast<double>(Unit(bu).trials);
            t = Await(r, t, bu, c_.read_unit + c_.read_trial * trials, c_.bytes_per_trial * trials);
          }
        }
      }
      if (std::find(shape_.replaying.begin(), shape_.replaying.end(), unit.agent) != shape_.replaying.end()) {
        // It replays the gate's runs: rerun here unless this rank ran their source at this point.
        const auto g = plan_.evals.find({unit.learn_seed, shape_.source, unit.learn_key});
        if (g != plan_.evals.end() && g->second.upper_bound(unit.point) != g->second.begin()) {
          const int src = std::prev(g->second.upper_bound(unit.point))->second;
          if (ran_on_[static_cast<std::size_t>(src)] != r) t += Work(r, t, Unit(src).seconds);
        }
      }
      t += Work(r, t, unit.seconds);
      const double trials = static_cast<double>(unit.trials);
      t = Write(r, t, c_.write_unit, kMessageBytes);  // the unit's row
      double stored = t;
      for (int p = 0; p < stores; ++p) {
        for (int i = 0; i < unit.traces; ++i) t = Write(r, t, c_.write_unit, kMessageBytes);  // its traced trials
        t = Write(r, t, c_.write_unit + c_.write_trial * trials, kMessageBytes + c_.bytes_per_trial * trials, &stored);
      }
      end_of_[static_cast<std::size_t>(u)] = stored;
    }
    events_.push({t, r});
  }

  // The wall, the server's load, and the bounds: work over the ranks, and the critical path (per
  // seed: its longest exploration, then its longest learning, then its longest evaluation).
  ScalingPoint Result() const {
    ScalingPoint out;
    out.ranks = ranks_;
    out.wall = end_;
    out.server_busy = end_ > 0 ? server_.busy / end_ : 0;
    out.learned = learned_;
    out.requests = requests_;
    out.writes = writes_;
    out.commits = commits_;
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
  const Plan plan_;
  UnitQueue queue_;
  Server server_;
  std::vector<double> end_of_;             // by unit: when it was stored
  std::vector<int> ran_on_;                // by unit: the rank that ran it
  std::vector<std::set<int>> learned_on_;  // by rank: the systems it has learned
  const int ranks_;
  long learned_ = 0, requests_ = 0, writes_ = 0, commits_ = 0, batched_ = 0;
  double batch_open_ = 0, end_ = 0, remote_busy_ = 0;
  using Event = std::pair<double, int>;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;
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

namespace mmrl::bench {

int MostRanksAt(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& costs,
                double efficiency, int cap) {
  const double one = Simulate(units, shape, costs, 1).wall;
  auto holds = [&](int r) {
    const double wall = Simulate(units, shape, costs, r).wall;
    return wall > 0 && one / (r * wall) >= efficiency;
  };
  int lo = 1, hi = cap;  // efficiency falls with the ranks (not strictly: a bisection finds one crossing)
  if (holds(hi)) return hi;
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace mmrl::bench
