// Every physical setting has a range Box2D can simulate (sim_config.h): at both ends of each the
// config either loads and trials run (Box2D would otherwise assert and abort this process), or
// mmrl's own check refuses it naming a key; just outside each, the config refuses it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/experiment/agent_registry.h"
#include "bench/experiment/experiment_config.h"
#include "sim/trial.h"

namespace mmrl::bench {
namespace {

struct Range {
  const char* key;
  double lo, hi;
};

const std::vector<Range> kRanges = {
    {"field.width", sim::kMinFieldLength, sim::kMaxFieldLength},
    {"field.length", sim::kMinFieldLength, sim::kMaxFieldLength},
    {"field.wall_thickness", sim::kMinBodyLength, sim::kMaxBodyLength},
    {"robot.half_length", sim::kMinBodyLength, sim::kMaxBodyLength},
    {"robot.half_width", sim::kMinBodyLength, sim::kMaxBodyLength},
    {"robot.density", sim::kMinDensity, sim::kMaxDensity},
    {"robot.max_wheel_force", 1e-6, sim::kMaxForce},
    {"robot.linear_damping", 0, sim::kMaxDamping},
    {"ball.radius", sim::kMinBodyLength, sim::kMaxBodyLength},
    {"ball.density", sim::kMinDensity, sim::kMaxDensity},
    {"opponent.half_size", sim::kMinBodyLength, sim::kMaxBodyLength},
    {"opponent.density", sim::kMinDensity, sim::kMaxDensity},
    {"opponent.speed", 1e-6, sim::kMaxSpeed},
    {"robot.wheel_base", sim::kMinBodyLength, 2 * sim::kMaxBodyLength},
    {"robot.angular_damping", 0, sim::kMaxDamping},
    {"robot.catch_depth", 1e-6, sim::kMaxBodyLength},
    {"robot.catch_half_width", 1e-6, sim::kMaxBodyLength},
    {"ball.linear_damping", 0, sim::kMaxDamping},
    {"episode.control_period", 1e-6, 10},
    {"episode.velocity_iterations", 1, 1000},
    {"episode.position_iterations", 1, 1000},
};

TEST(PhysicalRanges, BothEndsOfEveryRangeSimulateOrAreRefusedByOurCheck) {
  int simulated = 0;
  for (const Range& r : kRanges) {
    for (const double v : {r.lo, r.hi}) {
      const bool integer = std::string(r.key).find("iterations") != std::string::npos;
      const std::string o =
          integer ? fmt::format("{}={}", r.key, static_cast<long long>(v)) : fmt::format("{}={}", r.key, v);
      ExperimentConfig c;
      try {
        c = ParseExperimentConfig("episode:\n  max_steps: 40\n", "x.yaml", {o});
      } catch (const ConfigError& e) {  // e.g. a field too small for the bodies to start in
        EXPECT_NE(std::string(e.what()).find("spawn."), std::string::npos) << o << ": " << e.what();
        continue;
      }
      const auto agent = MakeAgent("chaser", {&c.spec, nullptr, nullptr});
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const sim::TrialResult t = sim::RunTrial(c.spec, *agent, seed);
        EXPECT_GE(t.steps, 1) << o;
      }
      ++simulated;
    }
  }
  EXPECT_GE(simulated, 30) << "most ends must be simulable, not refused";
}

TEST(PhysicalRanges, JustOutsideEveryRangeTheConfigRefusesNamingTheKey) {
  for (const Range& r : kRanges) {
    const bool integer = std::string(r.key).find("iterations") != std::string::npos;
    for (const double v : {r.lo > 1e-5 && !integer ? r.lo / 2 : -1.0, r.hi * 2, integer ? 2e9 : 1e40}) {
      const std::string o =
          integer ? fmt::format("{}={}", r.key, static_cast<long long>(v)) : fmt::format("{}={}", r.key, v);
      try {
        ParseExperimentConfig("", "x.yaml", {o});
        ADD_FAILURE() << o << " accepted";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(std::string("command line: ") + r.key), std::string::npos)
            << o << ": " << e.what();
        EXPECT_LT(std::string(e.what()).size(), 300u) << "no 309-digit numbers: " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace mmrl::bench
