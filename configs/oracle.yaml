# Baseline: oracle on the environment of ppo_ordered, same budget (env steps = evaluated gaits).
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
