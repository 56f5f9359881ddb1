# A large sweep for the scaling model (issue 31): 10 x 10 lambda x T, 20 learning seeds, every gated
# agent: 20 x (1 exploration + 1 learned system + 5 gated agents x 100 points + 5 gate-free agents)
# = 10,140 units, about 12 hours of one 2-core machine. Not meant to be run here: model it with
#   mmrl scaling STORE --sweep configs/sweep_large.yaml --ranks 1,16,64,256,1024
# where STORE is a run that recorded these agents' unit costs (docs/scaling.md).
base: paper.yaml
sweep:
  gate.lambda: logrange(5,160,10)
  gate.window: range(10,110,10)          # T = 10 .. 100 control steps
fixed:
  learn.seeds: 20
  eval.trials: 500
  eval.agents: [multi-module, likelihood-gate, filter-gate, filter-qmdp, shuffled-gate, one-module, oracle, fixed-stop,
                fixed-left, fixed-right]
