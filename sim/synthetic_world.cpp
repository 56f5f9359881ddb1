#include "sim/synthetic_world.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

#include <fmt/format.h>

#include "sim/opponent.h"
#include "sim/trial.h"

namespace mmrl::sim {
namespace {

// Sectors behaviour `name` moves per step: +1 counter-clockwise (left), -1 clockwise (right), +-2
// (fast-left, fast-right), 0 (stop).
int Direction(const std::string& name) {
  if (name == "left") return 1;
  if (name == "right") return -1;
  if (name == "fast-left") return 2;
  if (name == "fast-right") return -2;
  return 0;
}

// Where the trace draws the bodies: a schematic on the field (this world has no positions). The
// robot stands on the centre line facing +y, the ball lies 0.5 m per ring ahead of it (at its front
// once caught), the opponent 0.5 m away in the direction of its sector.
BodyPositions Schematic(const TrialSpec& spec, int ring, int sector, bool caught) {
  BodyPositions at;
  at.robot_x = 0.5 * spec.field.width;
  at.robot_y = 0.5;
  at.robot_theta = 0.5 * std::numbers::pi;
  at.ball_x = at.robot_x;
  at.ball_y = at.robot_y + (caught ? 0.15 : 0.5 * (ring + 1));
  const double bearing = at.robot_theta + 2.0 * std::numbers::pi * sector / spec.camera.sectors;
  at.opp_x = at.robot_x + 0.5 * std::cos(bearing);
  at.opp_y = at.robot_y + 0.5 * std::sin(bearing);
  return at;
}

}  // namespace

void ValidateSynthetic(const TrialSpec& spec) {
  const int sectors = spec.camera.sectors;
  if (sectors < 3) {  // with 2, moving either way lands in the same sector: left and right would be one law
    throw ParameterError("camera.sectors", fmt::format("the synthetic world needs >= 3 sectors, got {}", sectors));
  }
  if (spec.camera.heading_sectors != 1) {  // the world has no landmark: a heading factor would be constant
    throw ParameterError("camera.heading_sectors",
                         fmt::format("the synthetic world has no heading: camera.heading_sectors must be 1, got {}",
                                     spec.camera.heading_sectors));
  }
  const int actions = spec.Actions().Size();
  if (actions < sectors + 1) {
    throw ParameterError(std::vector<std::string>{"robot.wheel_levels", "camera.sectors"},
                         fmt::format("the synthetic world needs sectors + 1 = {} actions (a catch per sector and an "
                                     "approach), the wheel levels give {}",
                                     sectors + 1, actions));
  }
  for (const auto& name : spec.opponent.behaviours) {
    if (name != "stop" && name != "left" && name != "right" && name != "fast-left" && name != "fast-right") {
      throw ParameterError(
          "opponent.behaviours",
          fmt::format("the synthetic world knows stop, left, right, fast-left and fast-right, got '{}'", name));
    }
    if (std::abs(Direction(name)) == 2 && sectors < 5) {  // with 4, +2 and -2 land alike; with 3, +-2 is -+1
      throw ParameterError(
          std::vector<std::string>{"camera.sectors", "opponent.behaviours"},
          fmt::format("the synthetic world's '{}' moves two sectors: it needs >= 5 sectors, got {}", name, sectors));
    }
  }
}

std::vector<double> SyntheticMoveLaw(const SyntheticConfig& config, const std::string& name) {
  const int d = Direction(name);
  const double p = d != 0 ? config.move_prob : 0.0;
  const double jitter = (1.0 - p) * config.noise / 2;                                      // each way
  std::vector<double> law = {0.0, jitter, (1.0 - p) * (1.0 - config.noise), jitter, 0.0};  // -2, -1, 0, +1, +2
  law[static_cast<std::size_t>(d + 2)] += p;
  return law;
}

double SyntheticKl(const SyntheticConfig& config, const std::string& i, const std::string& j) {
  const auto p = SyntheticMoveLaw(config, i), q = SyntheticMoveLaw(config, j);
  double kl = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k] > 0.0) kl += q[k] > 0.0 ? p[k] * std::log(p[k] / q[k]) : INFINITY;
  }
  return kl;
}

TrialResult RunSyntheticTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed,
                              const TrialOptions& options) {
  core::Rng rng(seed);
  TrialResult result;
  const core::CellLayout cells = spec.camera.Layout();
  const int sectors = cells.sectors, rings = cells.rings;
  const SyntheticConfig& world = spec.synthetic;
  std::vector<int> direction;
  for (const auto& name : spec.opponent.behaviours) direction.push_back(Direction(name));
  BehaviourSchedule schedule(static_cast<int>(spec.opponent.behaviours.size()), spec.SwitchSteps());

  int ring = world.random_start ? rng.Index(rings) : rings - 1;
  int sector = rng.Index(sectors);
  core::Observation obs{cells.Cell(0, ring), cells.Cell(sector, 0), schedule.At(0, rng), {}, {}, 0};
  agent.Reset(obs);
  bool collided = false, caught = false;
  for (int step = 0; step < spec.episode.max_steps; ++step) {
    obs.true_behaviour = schedule.At(step, rng);
    const int action = agent.Act(obs, rng);
    // The opponent moves first: its behaviour's way with move_prob, else jitters with noise.
    const int d = direction[static_cast<std::size_t>(obs.true_behaviour)];
    if (d != 0 && rng.Uniform() < world.move_prob) {
      sector += d;
    } else if (rng.Uniform() < world.noise) {
      sector += rng.Uniform() < 0.5 ? -1 : 1;
    }
    sector = ((sector % sectors) + sectors) % sectors;
    if (action < sectors) {  // catch through sector `action`
      collided = sector == action;
      caught = !collided && ring == 0;
    } else if (action == sectors && ring > 0 && rng.Uniform() < world.approach_prob) {
      --ring;
    }
    result.steps = step + 1;
    core::Observation next{cells.Cell(0, ring), cells.Cell(sector, 0), obs.true_behaviour, {}, {}, 0};
    if (EndStep(agent, obs, action, step, collided, caught, cells, Schematic(spec, ring, sector, caught), next, result,
                options))
      break;
    obs = next;
  }
  result.collided = collided;
  result.final_ball_distance = caught ? 0.0 : ring + 1.0;  // in rings, not metres: there are none here
  result.final_opponent_distance = 1.0;
  return result;
}

}  // namespace mmrl::sim
