// `mmrl scaling DB --ranks 1,2,8,64,512`: predicts a stored sweep's wall time on R MPI ranks by
// replaying the unit costs its run recorded (table units) through the ranks' scheduler
// (bench/experiment/scaling_model.h), with rank 0's request costs measured here, now, on a
// scratch store, and the network given as assumptions. Writes scaling.md, scaling.csv and
// scaling.png (efficiency against ranks) into --out. With --sweep FILE, the units are those of
// the declared sweep FILE (bench::PlanUnits), each costed at the mean the store recorded for its
// stage and agent: a sweep too large to run here, modelled from one that ran.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

struct ScalingRequest {
  std::string db, run, out;
  std::string sweep;  ///< a declared sweep file whose units to model, costed from the store
  std::string ranks = "1,2,8,64,512";
  double latency_us = 20;             ///< one way, per message (an assumption: no network here)
  double bandwidth_gbs = 1.25;        ///< GB/s (10 GbE; an assumption)
  std::vector<std::string> measured;  ///< "R=SECONDS": measured walls to print beside the predictions
};

CLI::App* AddScalingCommand(CLI::App& app, ScalingRequest& request);
int ScalingCommand(const ScalingRequest& request);

}  // namespace mmrl::app
