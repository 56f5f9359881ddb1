# Self module assignment's positive control (issue 18): configs/synthetic.yaml with the modules
# created from the unlabelled exploration stream (learn.assignment: self), beside the labelled ones.
# The truth is known here: three behaviours of known KL (stop to left 2.16 nats per step), so the
# rule must create three modules of purity >= 0.9 and act as well as the labelled system. Variants:
#   opponent.behaviours=[left]                                                 one behaviour: never split
#   opponent.behaviours=[stop,left,right,fast-left,fast-right] camera.sectors=5   five behaviours
#   opponent.switch_period=0.5                                                 switches within episodes
# The rule's settings (learn.self.*) are at their defaults; docs/self_assignment.md.
name: self_assignment_synthetic
seed: 1
world: synthetic          # the discrete world of sim/synthetic_world.h, not the Box2D field
synthetic:
  move_prob: 0.9           # per step, left/right move one sector their way
  noise: 0.05              # per step, any behaviour otherwise moves one sector either way
  approach_prob: 0.1       # ~30 approach steps before the catch: time for a gate to identify
opponent:
  switch_period: 1000.0    # s: one behaviour per trial (30303 steps > max_steps)
  behaviours: [stop, left, right]
camera:
  sectors: 3               # three sectors: each is safe under two behaviours, none under all three
  ring_edges: [0.2, 0.4, 0.6, 0.8]   # four rings between robot and ball (the values only count them)
                           # -> 3 x 4 = 12 cells + not seen + terminal = 14 cells per object
episode:
  max_steps: 300
explore:
  episodes: 3000
  max_steps: 60
  hold_steps: 1            # a catch held 8 steps would collide; random actions every step
  heldout_episodes: 500
learn:
  seeds: 10
  assignment: self
planner:
  discount: 0.99
eval:
  trials: 500
  agents: [multi-module, self-assignment, one-module, oracle, random]
