# Baseline: random on the environment of ppo_ordered, same budget (env steps = evaluated gaits).
#   creep baseline random --config configs/random.yaml --seed 0 --set env.beta=0.85
name: random
algo: random
seed: 0
total_steps: 81_920
env:
  beta: 0.9
  encoding: ordered
baseline:
  batch_size: 256
log:
  eval_every: 2048
