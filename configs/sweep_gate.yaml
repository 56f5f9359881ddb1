# The gate's two parameters (eq. 3: g_i = prod over the last T steps of softmax_i(lambda * p^t)):
# lambda, the scale of the softmax, by T, the window, on a 6 x 6 grid (36 points) that holds the
# paper's lambda = 20, T = 30. Every point learns on 5 learning seeds and evaluates 500 trials per
# agent and seed: the multi-module system against the one-module system, the oracle and each fixed
# module (the best fixed module is the strongest control without a gate). Only multi-module depends
# on lambda and T; the others are the same at every point.
# The grammar of sweep files and of command-line sweeps: configs/sweep_examples.yaml.
base: paper.yaml                          # relative to this file's folder
sweep:                                    # the first axis varies slowest: point index = 6 * i_lambda + i_T
  gate.lambda: logrange(5,160,6)          # 5, 10, 20, 40, 80, 160 (each twice the last)
  gate.window: range(10,70,10)            # T = 10, 20, 30, 40, 50, 60 control steps (0.33 .. 2 s)
fixed:                                    # the same at every point
  learn.seeds: 5
  eval.trials: 500
  eval.agents: [multi-module, one-module, oracle, fixed-stop, fixed-left, fixed-right]
