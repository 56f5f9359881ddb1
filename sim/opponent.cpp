#include "sim/opponent.h"

#include <cmath>
#include <stdexcept>

#include "common/registry.h"

namespace mmrl::sim {
namespace {

struct BehaviourRow {
  const char* name;
  BehaviourFn velocity;
};

constexpr BehaviourRow kBehaviours[] = {
    {"stop",
     [](const OpponentView&, double) {
       return Vec2{0.0, 0.0};
     }},
    {"left",
     [](const OpponentView&, double v) {
       return Vec2{-v, 0.0};
     }},
    {"right",
     [](const OpponentView&, double v) {
       return Vec2{v, 0.0};
     }},
    // Twice the speed of left and right: with them, five behaviours (the synthetic world moves
    // them two sectors a step).
    {"fast-left",
     [](const OpponentView&, double v) {
       return Vec2{-2.0 * v, 0.0};
     }},
    {"fast-right",
     [](const OpponentView&, double v) {
       return Vec2{2.0 * v, 0.0};
     }},
    // Goes for the ball along x only, keeping its lane: a harder, ball-dependent opponent.
    {"block",
     [](const OpponentView& o, double v) {
       const double dx = o.ball.x - o.self.x;
       return Vec2{std::abs(dx) < 0.02 ? 0.0 : std::copysign(v, dx), 0.0};
     }},
};

const BehaviourRow* Find(const std::string& name) { return FindRow(kBehaviours, name); }

}  // namespace

bool IsKnownBehaviour(const std::string& name) { return Find(name) != nullptr; }

std::vector<std::string> BehaviourNames() {
  std::vector<std::string> out;
  for (const auto& row : kBehaviours) out.emplace_back(row.name);
  return out;
}

std::string KnownBehaviourNames() { return RowNames(kBehaviours); }

BehaviourFn FindBehaviour(const std::string& name) {
  const BehaviourRow* row = Find(name);
  if (row == nullptr) throw std::invalid_argument("unknown opponent behaviour '" + name + "'");
  return row->velocity;
}

BehaviourSchedule::BehaviourSchedule(int num_behaviours, int switch_steps)
    : num_behaviours_(num_behaviours), switch_steps_(switch_steps) {
  if (num_behaviours < 1) throw std::invalid_argument("BehaviourSchedule: num_behaviours must be >= 1");
  if (switch_steps < 1) throw std::invalid_argument("BehaviourSchedule: switch_steps must be >= 1");
}

int BehaviourSchedule::At(int step, core::Rng& rng) {
  if (step == last_step_) return current_;
  if (current_ < 0 || step % switch_steps_ == 0) current_ = rng.Index(num_behaviours_);
  last_step_ = step;
  return current_;
}

}  // namespace mmrl::sim
