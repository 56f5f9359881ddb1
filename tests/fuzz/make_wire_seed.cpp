// Writes the record_wire fuzz target's seeds into a folder: one message of each kind (the first
// byte picks the kind, as fuzz_record_wire.cpp reads it), from records with every field set.
// Usage: make_wire_seed FOLDER
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/record_wire.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_wire_seed FOLDER\n");
    return 2;
  }
  namespace fs = std::filesystem;
  using mmrl::app::wire::Writer;
  fs::create_directories(argv[1]);
  mmrl::records::AgentRecord agent;
  agent.name = "multi-module";
  agent.description = "modules gated by likelihood";
  agent.group = "gate";
  agent.trials.resize(2);
  agent.trials[0].seed = 7;
  agent.trials[0].outcome = "caught";
  agent.trials[0].success = true;
  agent.trials[0].steps = 40;
  agent.trials[1].outcome = "timeout";
  mmrl::records::LearnSeedRecord seed;
  seed.index = 1;
  mmrl::records::PlanRecord plan;
  plan.name = "stop";
  std::vector<mmrl::records::TraceRow> trace(3);
  mmrl::bench::UnitRow unit;
  unit.unit = "evaluate 0 1 multi-module";
  unit.kind = "evaluate";
  unit.agent = "multi-module";
  unit.seconds = 0.25;
  unit.trials = 300;
  const std::string messages[] = {Writer().Agent(agent).Bytes(), Writer().Seed(seed).Bytes(),
                                  Writer().Plan(plan).Bytes(), Writer().Trace(trace).Bytes(),
                                  Writer().Unit(unit).Bytes()};
  for (int kind = 0; kind < 5; ++kind) {
    std::ofstream out(fs::path(argv[1]) / ("kind" + std::to_string(kind)), std::ios::binary);
    out << static_cast<char>(kind) << messages[kind];
  }
  return 0;
}
