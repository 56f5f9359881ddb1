seed: 3
gate:
  lambda: 5
#overrides
eval.trials=10
gate.window=7
