# The paper's experiment (Takahashi, Edazawa & Asada): a robot with an omni-directional camera
# catches a ball while avoiding an opponent that switches between "stop", "left" and "right"
# after a fixed period. Every key is optional (defaults shown); unknown keys are errors.
# Override any of them from the command line as dotted key=value, e.g. opponent.speed=0.5.
name: paper
seed: 1                    # base seed: trial seeds = mix(seed, sweep point, learning seed, trial)
world: field               # the registered world trials run in: field (Box2D) or synthetic (`mmrl keys`)

field:                     # top-down, walled, zero gravity; x across, y from the robot's end
  width: 3.0               # m
  length: 4.0              # m
  wall_thickness: 0.1      # m

robot:                     # power-wheeled steering (two wheels on the lateral axis)
  half_length: 0.1         # m (a 0.2 m x 0.2 m body)
  half_width: 0.1          # m
  density: 25.0            # kg/m^2 -> 1 kg
  wheel_base: 0.2          # m between the wheels
  max_wheel_force: 1.0     # N per wheel at command 1: top speed ~1 m/s with the damping below
  linear_damping: 2.0      # 1/s, floor rolling resistance (plus no sideways skid at the wheels)
  angular_damping: 4.0     # 1/s
  catch_depth: 0.04        # m: the ball counts as caught when its centre is within
  catch_half_width: 0.1    #   [front, front + ball radius + depth] x [-half width, +half width] (the whole front face)
  wheel_levels: [-1, 0, 1] # per-wheel command levels: 3 x 3 = 9 actions

ball:
  radius: 0.05             # m
  density: 10.0            # kg/m^2 (~0.08 kg: robot and opponent push it)
  linear_damping: 1.0      # 1/s
  restitution: 0.3

opponent:                  # a heavy box that drives laterally; it stands between robot and ball
  half_size: 0.15          # m (0.3 m square)
  density: 200.0           # kg/m^2 (18 kg: the robot cannot shove it aside)
  speed: 0.4               # m/s for "left" (-x) and "right" (+x); 40% of the robot's top speed
  switch_period: 2.0       # s (60 control steps): a new behaviour is drawn uniformly, maybe the same
  behaviours: [stop, left, right]   # also known: block (follows the ball's x)
  at_wall: stop            # at a side wall a moving opponent stays pressed (pinned); wrap: re-enters at the other side

camera:                    # omni-directional mirror: image radius r = d / (d + mirror_scale)
  sectors: 8               # 45-degree bearing sectors, sector 0 centred straight ahead
  mirror_scale: 0.5        # m
  ring_edges: [0.4, 0.6, 0.75, 0.9]  # r edges = 0.33, 0.75, 1.5 and 4.5 m; beyond: "not seen"
                           # -> 8 x 4 = 32 cells + not seen + terminal = 34 cells per object
  heading_sectors: 1       # >1: the far goal centre's bearing sector joins the state (heading factor);
                           # 1: none, the paper's state (docs/identifiability.md)

episode:
  control_period: 0.033    # s per action, as the paper's 33 ms image processing
  substeps: 2              # physics steps per action
  max_steps: 300           # ~10 s, then a timeout (a failure)
  velocity_iterations: 8
  position_iterations: 3

spawn:                     # start positions, drawn from the trial's seed, never overlapping
  robot_y_min: 0.3         # m: the robot starts near its end wall, facing +y
  robot_y_max: 0.8
  opponent_y_min: 1.6      # m: the opponent's lane lies across the robot's way to the ball
  opponent_y_max: 2.2
  ball_y_min: 2.8          # m: the ball lies beyond the opponent
  ball_y_max: 3.6
  heading_spread: 0.5      # rad around +y
  min_gap: 0.1             # m of free space between bodies at the start
  opponent_side_margin: 0.0  # m further from the side walls the opponent starts

synthetic:                 # settings of `world: synthetic`, the discrete positive-control world (no Box2D;
                           # configs/synthetic.yaml, docs/identifiability.md), same pipeline and report
  move_prob: 0.9           # synthetic world only: chance per step that left/right move one sector their way
  noise: 0.05              #   chance per step that the opponent otherwise jitters one sector either way
  approach_prob: 0.1       #   chance that an approach action brings the ball one ring nearer
  random_start: false      #   the ball starts at any ring (exploration sets it with explore.spawn_anywhere)

explore:                   # the learning phase: random actions, opponent switching as usual
  episodes: 6000           # episodes, run in parallel (~1.7 M transitions)
  max_steps: 300           # steps per exploration episode at most
  hold_steps: 8            # each random action is held 8 steps (0.26 s) so the robot gets up to speed
  spawn_anywhere: true     # robot, ball and opponent start anywhere, so every cell gets visited
  heldout_episodes: 500    # further episodes never fitted: each opponent model's log-loss on each behaviour's data
  heading_spread: -1       # rad: the robot's start heading, +y +- this; -1: pi with spawn_anywhere, else spawn's
  opponent_side_margin: -1 # m further from the side walls the exploring opponent starts; -1: spawn's

learn:                     # learning seeds, the unit of inference: each explores, fits and plans anew, and
  seeds: 10                # every agent is evaluated on that seed's trial seeds; intervals and tests run across them
  assignment: supervised   # the paper's: one module per behaviour, fed by the behaviour labels. self: also modules
                           # created from the unlabelled stream, for agent self-assignment (configs/self_assignment.yaml)
  self:                    # learn.assignment self only (docs/self_assignment.md)
    criterion: heldout     # heldout: held-out episodes' log-likelihood, every module path summed (a split pays
                           # no prior); posterior: the hard path's evidence + switching prior (issue 18's)
    heldout_every: 5       # heldout: every 5th exploration episode is held out of the fit and scores it
    concentration: 10.0    # heldout: a module's rows are centred on the pooled law with this weight (observations)
    creation_threshold: 10.0  # nats a new module must add to the criterion's score
    min_segment: 5         # transitions: shorter runs of one module join their neighbour
    max_modules: 8
    hazard: 0.02           # switching prior per observed transition
    candidates: 6          # seed runs tried for each new module
    max_iterations: 30     # hard-EM passes per proposal

model:                     # experience counts -> forward models (eq. 1) and the reward model
  prior: 0.5               # Dirichlet pseudo-count per (cell, action) row, spread over all next cells
  reward_catch: 1.0
  reward_collision: -1.0
  reward_step: 0.0

planner:                   # value iteration on each module's model (eq. 2)
  method: value-iteration  # or policy-iteration (exact evaluation by UMFPACK's sparse LU; slower on these dense rows)
  form: factored           # factored: Q_a = Pb_a (R + gamma V) Po_a^T, never the joint matrix; explicit: joint matrices
  warm_start: false        # true: each module's value iteration starts from the pooled model's values (fewer
                           # sweeps; V within the tolerance's bound of a cold start's, not its bits)
  discount: 0.99           # horizon ~100 steps = 3.3 s, the time to cross the field
  tolerance: 1.0e-6        # stop when max |V_k+1 - V_k| < tolerance
  max_iterations: 5000

gate:                      # eq. 3: g_i = prod over the last T steps of softmax_i(lambda * p^t)
  kind: softmax-product    # the gating rule (see `mmrl keys`); softmax-product is eq. 3, the paper's. Also:
                           # likelihood (sum of log p over the last T steps, no lambda) and filter (exact
                           # Bayesian posterior over modules, reset at each behaviour redraw; no window)
  lambda: 20.0
  window: 30               # T, observed transitions: control steps (1 s), or holds with decisions at state changes
  act: select              # select: greedy on the selected module's Q (the paper's); qmdp: argmax_a sum_i g_i Q_i(s,a)
  signal: opponent         # p_i = P_opp,i(o'|o,a), the opponent transition; joint: P_ball(b'|b,a) P_opp,i(o'|o,a),
                           # the paper's wording ("the observed state transition"); the ball factor is common to all
                           # modules, so it changes only softmax-product (lambda * p is not scale-free)

eval:
  # Trials per agent and learning seed, the same seeds for every agent (paired design). 1000, not more:
  # across 10 learning seeds the rates spread by 4-11 points (sd), while 1000 trials give a seed's rate a
  # binomial sd of 1.2 points, so more trials per seed would barely narrow the intervals across seeds.
  trials: 1000
  # the paper's two systems; the other gates (likelihood, Bayesian filter, filter acting by QMDP); the
  # oracle and the random floor; and the controls: one fixed module per behaviour (the whole trial, no
  # gate) and the shuffled gate (the gate's own module runs replayed blind to the observations).
  # Also known: chaser, fixed-block (see `mmrl keys`).
  agents: [multi-module, one-module, likelihood-gate, filter-gate, filter-qmdp, oracle, random, fixed-stop,
           fixed-left, fixed-right, shuffled-gate]
  # Learned agents choose a new action every decision_steps control steps and hold it between; the gates
  # still observe every step. 1: re-decide every 33 ms step, the paper's reading. Exploration holds each
  # random action explore.hold_steps (8), so the models never saw actions changed faster than that.
  decision_steps: 1
  equivalence_margin: 0.03 # the declared contrasts' equivalence margin (3 points): "no difference" needs TOST p < 0.05
  # Adaptive budgets (off: every agent runs all its trials, as the paper's comparison needs). On, a gated
  # agent's trials on a learning seed run in blocks and stop once its paired comparison with the baseline
  # is decided by an anytime-valid rule (type-I error <= alpha however often it looks); the baseline and
  # the other agents run in full. Trials saved are the gated agents'; see README "Adaptive budgets".
  adaptive:
    enabled: false
    baseline: one-module   # an agent of eval.agents that does not read the gate
    alpha: 0.05            # stop once the e-value reaches 1/alpha = 20
    block: 100             # trials between looks

decisions:
  # false: decide every step (eval.decision_steps) and explore with actions held explore.hold_steps, the
  # paper's reading. true (Asada et al., Machine Learning 23, 1996): every action, exploration's and every
  # learned agent's, is held until the observed state (ball cell, heading sector, opponent cell) changes or
  # max_hold steps pass; the models are the same per-step counts (a hold of t steps is t - 1 stays and one
  # exit), the planner discounts by the steps held (a semi-MDP), and the gates score whole holds.
  at_state_changes: false
  max_hold: 30             # control steps (1 s) a decision is held at most
