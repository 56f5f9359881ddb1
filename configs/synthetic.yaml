# The positive control: the same explore, fit, plan, gate, evaluate and diagnostics path as the
# paper's experiment, on a discrete synthetic world instead of Box2D (sim/synthetic_world.h).
# The opponent sits in one of three sectors near the robot; "left" moves it one sector
# counter-clockwise with probability synthetic.move_prob each step, "right" clockwise, "stop"
# not at all, and every behaviour jitters one sector either way with probability synthetic.noise.
# The robot approaches the ball (action 3, one ring nearer with probability approach_prob) and
# then catches it through one of the three sectors (actions 0-2); it collides if the opponent
# moves into that sector. Every sector is safe under exactly two behaviours and none under all
# three, so knowing the behaviour is what wins: the oracle must beat every fixed module, and a gate
# that identifies the behaviour must come close to the oracle. The per-step KL between behaviours
# is known in closed form (stop to left here: 2.16 nats per step); set synthetic.move_prob=0 to make the
# behaviours identical (KL 0: every gate at chance). Runs in seconds.
name: synthetic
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
planner:
  discount: 0.99
eval:
  trials: 500
  agents: [multi-module, one-module, likelihood-gate, filter-gate, oracle, random, fixed-stop, fixed-left,
           fixed-right, shuffled-gate]
