# configs/sweep_gate.yaml with adaptive budgets: the same 6 x 6 grid of lambda x T, learning seeds,
# agents and trial seeds, but multi-module (the only agent here that reads the gate) runs its trials
# on a learning seed in blocks of 100 and stops as soon as its paired comparison with one-module is
# decided: the e-value of the discordant pairs (a Beta(1/2, 1/2) mixture, bench/experiment/sequential.h)
# reaches 1/alpha = 20. A seed on which the two succeed equally often stops decided with probability
# at most 0.05, however often one looks; an undecided seed runs all 500 trials. The baselines always run
# in full. The question it answers fast is the design's: which settings beat one module? Its
# comparisons with the oracle and the best fixed module rest on fewer trials (read them from the full
# sweep); README "Adaptive budgets" says what the rule controls and what it does not.
#   mmrl sweep configs/sweep_gate_adaptive.yaml
base: paper.yaml                          # relative to this file's folder
sweep:                                    # the first axis varies slowest: point index = 6 * i_lambda + i_T
  gate.lambda: logrange(5,160,6)          # 5, 10, 20, 40, 80, 160 (each twice the last)
  gate.window: range(10,70,10)            # T = 10, 20, 30, 40, 50, 60 control steps (0.33 .. 2 s)
fixed:                                    # the same at every point
  learn.seeds: 5
  eval.trials: 500
  eval.agents: [multi-module, one-module, oracle, fixed-stop, fixed-left, fixed-right]
  eval.adaptive.enabled: true
  eval.adaptive.baseline: one-module
  eval.adaptive.alpha: 0.05
  eval.adaptive.block: 100
