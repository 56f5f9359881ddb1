# Small, fast config for CI and tests: the paper's set-up with fewer trials.
name: smoke
seed: 7
eval:
  trials: 200
