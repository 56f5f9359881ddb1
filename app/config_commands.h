// The commands that read a config and run no learning: `mmrl check` (validate, print every
// setting and where it came from), `mmrl keys` (every key with unit, range, default, meaning) and
// `mmrl trials` (a batch of trials of an agent that needs no learning).
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

class Cluster;

struct CheckRequest {
  std::string config;
  std::vector<std::string> overrides;
};
CLI::App* AddCheckCommand(CLI::App& app, CheckRequest& request);
int CheckCommand(const CheckRequest& request, Cluster*);

struct KeysRequest {
  bool markdown = false;
};
CLI::App* AddKeysCommand(CLI::App& app, KeysRequest& request);
int KeysCommand(const KeysRequest& request, Cluster*);

struct TrialsRequest {
  std::string config;
  std::vector<std::string> overrides;
  std::string policy = "chaser";
  int trials = 0;  ///< 0: eval.trials
  int threads = 0;
  bool json = false;
};
CLI::App* AddTrialsCommand(CLI::App& app, TrialsRequest& request);
int TrialsCommand(const TrialsRequest& request, Cluster*);

}  // namespace mmrl::app
