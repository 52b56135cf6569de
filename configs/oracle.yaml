# Baseline: the exact LP oracle on ppo_ordered.yaml's environment (no env steps): the
# optimum every table's "margin / optimum" divides by, at one beta or on a grid.
# Achieves: the certified optimum (beta - 3/4 for the quadruped). Results: the oracle rows
# of results/fixed_beta/, results/contextual/ and results/insects/.
#   creep baseline oracle --config configs/oracle.yaml --set env.beta=0.85  (no env steps)
name: oracle
algo: oracle
seed: 0
total_steps: 81_920
env:
  beta: 0.9
  encoding: ordered
log:
  eval_every: 2048
