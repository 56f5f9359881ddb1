# Small, fast config for CI and the end-to-end test: the paper's field with a coarser camera
# (6 sectors x 3 rings = 20 cells per object, 400 joint states), less exploration, 300 trials.
name: smoke
seed: 7
camera:
  sectors: 6
  ring_edges: [0.5, 0.75, 0.9]
explore:
  episodes: 800
planner:
  discount: 0.98
eval:
  trials: 300
