#include "sim/field_world.h"

#include <cmath>
#include <optional>
#include <vector>

#include "sim/omni_camera.h"
#include "sim/opponent.h"
#include "sim/soccer_world.h"
#include "sim/spawn.h"
#include "sim/trial.h"

namespace mmrl::sim {
namespace {

constexpr double kPinnedMove = 0.002;  // m: a driven opponent that moves less across a step is pinned

// Where the three bodies are after a step: read once for the finite check, the image and the trace.
BodyPositions Positions(const SoccerWorld& world) {
  const Pose r = world.Robot();
  const Vec2 b = world.Ball(), o = world.Opponent();
  return {r.x, r.y, r.theta, b.x, b.y, o.x, o.y};
}

core::Observation Observe(const BodyPositions& p, const OmniCamera& camera, const SectorFinder& headings,
                          const Vec2& landmark, int behaviour) {
  const Viewpoint at(p.robot_x, p.robot_y, p.robot_theta);  // one cosine and sine of the heading per image
  const ImagePoint ball = camera.See(at, p.ball_x, p.ball_y);
  const ImagePoint opp = camera.See(at, p.opp_x, p.opp_y);
  const core::Direction to_landmark = OmniCamera::Toward(at, landmark.x, landmark.y);  // its bearing only
  return {ball.cell,      opp.cell,    behaviour,
          ball.direction, to_landmark, headings.Sectors() > 1 ? headings.Of(to_landmark.x, to_landmark.y) : 0};
}

bool Finite(const BodyPositions& p) {
  return std::isfinite(p.robot_x) && std::isfinite(p.robot_y) && std::isfinite(p.robot_theta) &&
         std::isfinite(p.ball_x) && std::isfinite(p.ball_y) && std::isfinite(p.opp_x) && std::isfinite(p.opp_y);
}

}  // namespace

TrialResult RunFieldTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed, const TrialOptions& options) {
  core::Rng rng(seed);
  TrialResult result;
  const std::optional<Spawn> spawn = TrySampleSpawn(spec, rng);
  if (!spawn) {  // only settings on the edge of feasibility get here (Validate() probes them)
    result.outcome = Outcome::kInvalid;
    return result;
  }
  SoccerWorld world(spec, *spawn);
  const OmniCamera camera(spec.camera);
  const core::CellLayout& cells = camera.Layout();
  const SectorFinder headings(spec.camera.heading_sectors);
  const core::ActionSet actions = spec.Actions();
  BehaviourSchedule schedule(static_cast<int>(spec.opponent.behaviours.size()), spec.SwitchSteps());
  std::vector<BehaviourFn> behaviours;
  for (const auto& name : spec.opponent.behaviours) behaviours.push_back(FindBehaviour(name));
  const double dt = spec.episode.control_period / spec.episode.substeps;
  const Vec2 landmark{0.5 * spec.field.width, spec.field.length};  // the far goal's centre

  core::Observation obs = Observe(Positions(world), camera, headings, landmark, schedule.At(0, rng));
  agent.Reset(obs);
  for (int step = 0; step < spec.episode.max_steps; ++step) {
    obs.true_behaviour = schedule.At(step, rng);  // drawn once per switch (At(0) above already drew step 0)
    const int action = agent.Act(obs, rng);
    const BehaviourFn behaviour = behaviours[static_cast<std::size_t>(obs.true_behaviour)];
    bool caught = false, driven = false;
    const double opponent_x = world.Opponent().x;
    const double jumped = world.OpponentJumpX();
    for (int k = 0; k < spec.episode.substeps && !world.Collided() && !caught; ++k) {
      const Pose r = world.Robot();
      const OpponentView view{world.Opponent(), {r.x, r.y}, world.Ball()};
      const Vec2 velocity = behaviour(view, spec.opponent.speed);
      driven = driven || velocity.x != 0.0;
      world.Step(actions.Command(action), velocity, dt);
      caught = world.BallInCatchZone();
    }
    // A re-entry at the other wall (opponent.at_wall: wrap) is not a move: its jump is taken out.
    const double moved = world.Opponent().x - opponent_x - (world.OpponentJumpX() - jumped);
    obs.opponent_pinned = driven && std::abs(moved) < kPinnedMove;
    obs.opponent_motion = std::abs(moved) < kPinnedMove ? 0 : (moved > 0.0 ? 1 : -1);
    result.steps = step + 1;
    const BodyPositions at = Positions(world);
    if (!Finite(at)) {  // a non-finite step never reaches the models or the trace
      result.outcome = Outcome::kInvalid;
      break;
    }
    core::Observation next = Observe(at, camera, headings, landmark, obs.true_behaviour);
    if (EndStep(agent, obs, action, step, world.Collided(), caught, cells, at, next, result, options)) break;
    obs = next;
  }
  result.collided = world.Collided();
  const Pose r = world.Robot();
  const Vec2 b = world.Ball(), o = world.Opponent();
  result.final_ball_distance = std::hypot(b.x - r.x, b.y - r.y);
  result.final_opponent_distance = std::hypot(o.x - r.x, o.y - r.y);
  return result;
}

}  // namespace mmrl::sim
