# Every form of the sweep grammar (Hydra's), on the smoke config; `mmrl sweep` reads files like this.
# A sweep is a base config, axes and fixed overrides. Its points are the cartesian product of the
# axes, the first axis varying slowest; a point's index is its position in that order, and its id
# lists the axes' values ("gate.lambda=10,gate.window=10,..."), so the same sweep always gives
# the same indices and ids. This file has 3 x 3 x 3 x 2 x 2 x 2 x 2 x 2 = 864 points.
#
# The same expressions work as command-line arguments, applied after the file's and replacing its
# entries for the same keys (a zip only as a whole), e.g.
#   gate.lambda=5,10,20                 gate.window=range(10,70,10)
#   eval.agents=[multi-module,oracle],[multi-module,one-module]   (only top-level commas split)
#   zip(gate.lambda,gate.window)=(5,10),(20,30),(40,60)
#   learn.seeds=5                       (no comma, no function: a fixed override, not an axis)
#
# Values are checked before any work: every key must exist, and every point's config must
# validate (types and ranges), or the error names the line and column of the expression.
base: smoke.yaml                        # the base config, relative to this file's folder (required)

sweep:                                  # key: expression, or key: a YAML list of values
  # A choice list: values separated by top-level commas (choice(10,20,40) means the same).
  gate.lambda: 10,20,40
  # range(start, stop[, step]): Python's range, stop excluded, step 1 by default (may be < 0).
  # Integers stay integers; with a float anywhere the values are start + i*step (not summed up),
  # written with 12 significant digits: range(0.1,0.4,0.1) is 0.1, 0.2, 0.3.
  gate.window: range(10,40,10)          # 10, 20, 30
  # logrange(start, stop, num): numpy.geomspace, num values from start to stop (both included),
  # evenly spaced in log; start, stop > 0, num >= 1.
  model.prior: logrange(0.1,10,3)       # 0.1, 1, 10
  # sample(domain, n=N, seed=S): N values drawn from the domain, deterministically from the seed S
  # (the SplitMix64 stream of S; see bench/config/sweep.h). Domains:
  #   interval(lo,hi)     uniform in [lo, hi); the values are sorted ascending
  #   loginterval(lo,hi)  log-uniform in [lo, hi), 0 < lo
  #   range(...)          without replacement (N at most the range's length), in the range's order
  opponent.speed: sample(interval(0.3,0.5), n=2, seed=7)
  planner.tolerance: sample(loginterval(1e-7,1e-5), n=2, seed=3)
  explore.hold_steps: sample(range(4,12), n=2, seed=1)
  # zip(k1,k2,...): keys varied together, one axis of tuples with one value per key.
  zip(planner.discount,planner.max_iterations): (0.95,2000),(0.99,5000)
  # A YAML list is a list of values; here each value is itself a list.
  eval.agents:
    - [multi-module, one-module]
    - [multi-module, oracle]

fixed:                                  # optional: plain overrides, the same at every point
  learn.seeds: 2                        # the learning seeds are a setting of every point, never an axis
  eval.trials: 100
