// `mmrl sweep SWEEP_FILE|CONFIG [expr ...] [--db DB] [--out DIR]`: expands and validates every
// point before any work, runs them with stage caching into the results store (resumable: the same
// command again continues where it stopped), then writes the sweep report from the store.
#pragma once

#include <string>
#include <vector>

namespace mmrl::app {

struct SweepRequest {
  std::string path;                ///< a sweep file (top-level `base:`) or a config
  std::vector<std::string> exprs;  ///< sweep expressions and key=value overrides
  std::string db;                  ///< results store (default: <out>/results.db)
  std::string out;                 ///< report folder (default: out/<name>)
  std::string name;                ///< run name in the store (default: the sweep file's stem, or <config name>-sweep)
  int threads = 0;
  int traces = 0;                  ///< per-step traces of the first N trials of every gated unit, into the store
  bool dry_run = false;            ///< list the points and what would be reused, run nothing
  bool allow_revision_change = false;
};

int SweepCommand(const SweepRequest& request);

}  // namespace mmrl::app
