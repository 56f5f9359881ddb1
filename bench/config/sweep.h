// Sweeps in Hydra's grammar: a base config, axes of values and fixed overrides, expanded into
// points (each a list of "key=value" overrides of the base config). Read from the command line
// and from a sweep file (configs/sweep_examples.yaml shows every form):
//
//   key=a,b,c                         a choice list; only top-level commas split, so
//                                     eval.agents=[a,b],[c] is two values (choice(a,b,c) too)
//   key=range(start,stop[,step])      Python's range: stop excluded, step 1 by default, step
//                                     may be negative; integers when all three are integers,
//                                     else floats computed as start + i*step (no accumulation)
//   key=logrange(start,stop,num)      numpy.geomspace: num values from start to stop, both
//                                     included, evenly spaced in log; start, stop > 0, num >= 1
//   key=sample(D, n=N, seed=S)        N values drawn from D = range(...), interval(lo,hi)
//                                     (uniform) or loginterval(lo,hi) (log-uniform, lo > 0);
//                                     a range is sampled without replacement; see SampleSeed
//   zip(k1,k2)=(a1,a2),(b1,b2)        keys varied together: one axis of tuples, each with one
//                                     value per key
//   key=value                         no top-level comma, no function: a fixed override
//
// A sweep file (YAML) holds exactly these keys:
//
//   base: paper.yaml                 required; the base config, relative to the sweep file's folder
//   sweep:                           required ({} for none); key: expression, or key: a YAML list
//     gate.lambda: 5,10,20           of values (each a scalar or a list); a plain value here is a
//     gate.window: [10, 20]          fixed override too; zip(k1,k2): (a1,a2),(b1,b2) or a list
//     zip(model.prior,planner.discount): [[0.5, 0.99], [1, 0.95]]     of [a1, a2] lists
//   fixed:                           optional; key: one value (a list is the value itself)
//     learn.seeds: 5
//
// Command-line expressions apply after the file's: each replaces the file's entries for its keys
// (an axis keeps its place), a file's zip only as a whole. A key given twice is an error.
//
// Floats that the grammar computes are written with 12 significant digits (range(0,1,0.1)
// gives 0.3, not 0.30000000000000004). learn.seeds is a setting of every point, never an axis.
//
// The points are the cartesian product of the axes, the first axis varying slowest; a point's
// index is its position in that order, so the same sweep always gives the same indices and ids.
// Everything here is syntax: which keys exist and which values they take is checked against the
// experiment's schema by bench/experiment/sweep_spec.h, before any work starts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bench/config/config_error.h"
#include "bench/config/config_schema.h"

namespace mmrl::bench {

/// One axis: keys (one, or several zipped) and its values, values[i][k] for keys[k].
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;
  std::string expression;  ///< as written, for messages ("range(5,65,10)")
  Location key_where;      ///< where the key was written ("command line: k=..." for arguments)
  Location where;          ///< where the expression was written
};

/// One fixed override: the same value at every point.
struct SweepFixed {
  std::string key, value;
  Location key_where, where;
};

/// A parsed sweep: the base config, the axes in order (first varies slowest), fixed overrides.
struct SweepSpec {
  std::string base_path;  ///< the base config file, resolved against the sweep file's folder
  Location base_where;    ///< where `base:` was written (file only)
  std::vector<SweepAxis> axes;
  std::vector<SweepFixed> fixed;
  /// The number of points (the product of the axes' lengths; 1 without axes).
  std::size_t Size() const;
};

/// One point of a sweep.
struct SweepPoint {
  int index = 0;                       ///< position in the expansion order
  std::string id;                      ///< "gate.lambda=5,gate.window=10": the axes' values; "base" without axes
  std::vector<std::string> overrides;  ///< fixed overrides, then one "key=value" per axis key
};

/// The most points a sweep may have.
inline constexpr std::size_t kMaxSweepPoints = 1'000'000;

/// Parses a sweep file's text (`file` names it in messages and locates `base:`), then the
/// command-line expressions, which replace the file's entries for the same keys (a file's zip
/// only as a whole). Syntax only: ConfigError "file:line:col: key: what" / "command line:
/// arg: key: what".
SweepSpec ParseSweep(const std::string& yaml_text, const std::string& file, const std::vector<std::string>& cli_exprs);

/// ParseSweep on the file at `path`.
SweepSpec ReadSweepFile(const std::string& path, const std::vector<std::string>& cli_exprs);

/// A sweep given on the command line alone, over the config file `base_path`.
SweepSpec ParseSweepArgs(const std::string& base_path, const std::vector<std::string>& cli_exprs);

/// True when the YAML file at `path` is a sweep file (a map with a top-level `base` key), false
/// for anything else (a config); ConfigError when it cannot be read.
bool IsSweepFile(const std::string& path);

/// Every point, in index order.
std::vector<SweepPoint> Expand(const SweepSpec& spec);

/// The point id of one combination of the axes' value indices (one index per axis).
std::string PointId(const SweepSpec& spec, const std::vector<std::size_t>& value_index);

/// The seeded stream sample(...) draws from: draw k (0-based) is SplitMix64(S + k * 0x9E3779B97F4A7C15)
/// (core/rng.h's mixer; bench/config does not include core). interval(lo,hi) takes
/// lo + (hi - lo) * u_k, loginterval exp(log lo + (log hi - log lo) * u_k), u_k = (draw >> 11) * 2^-53;
/// range(...) with m values is a partial Fisher-Yates shuffle, draw k picking position
/// k + ((draw >> 32) * (m - k) >> 32). Samples of an interval are sorted ascending, samples of a
/// range keep the range's order.
std::uint64_t SampleDraw(std::uint64_t seed, std::uint64_t k);

/// Refuses an axis whose values (tuples) repeat: two points would share an id.
void CheckDistinctValues(const SweepAxis& axis);

}  // namespace mmrl::bench
