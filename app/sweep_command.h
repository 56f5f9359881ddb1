// `mmrl sweep SWEEP_FILE|CONFIG [expr ...] [--db DB] [--out DIR]`: expands and validates every
// point before any work, runs them with stage caching into the results store (resumable: the same
// command again continues where it stopped), then writes the sweep report from the store.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

struct SweepRequest {
  std::string path;                ///< a sweep file (top-level `base:`) or a config
  std::vector<std::string> exprs;  ///< sweep expressions and key=value overrides
  std::string db;                  ///< results store (default: <out>/results.db)
  std::string out;                 ///< report folder (default: out/<name>)
  std::string name;                ///< run name in the store (default: the sweep file's stem, or <config name>-sweep)
  int threads = 0;
  int traces = 0;        ///< per-step traces of the first N trials of every gated unit, into the store
  bool dry_run = false;  ///< list the points and what would be reused, run nothing
  bool allow_revision_change = false;
  std::string shard;        ///< "i/N": run job-array shard i of N into its own store (see `mmrl merge`)
  bool force = false;       ///< write into an existing folder that is not an mmrl output folder
  bool no_figures = false;  ///< the sweep report without its PNG figures
};

class Cluster;

/// Declares `mmrl sweep` and its options on `app`, parsing into `request`.
CLI::App* AddSweepCommand(CLI::App& app, SweepRequest& request);

/// Runs the sweep in this process, or, given a cluster, on every MPI rank (each rank calls it).
int SweepCommand(const SweepRequest& request, Cluster* cluster = nullptr);

/// Parses a shard "i/N" (0 <= i < N); std::invalid_argument naming what was expected.
std::pair<int, int> ParseShard(const std::string& text);

}  // namespace mmrl::app
