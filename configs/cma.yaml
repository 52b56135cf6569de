# Baseline: cma on the environment of ppo_ordered, same budget (env steps = evaluated gaits).
#   creep baseline cma --config configs/cma.yaml --seed 0 --set env.beta=0.85
name: cma
algo: cma
seed: 0
total_steps: 81_920
env:
  beta: 0.9
  encoding: ordered
log:
  eval_every: 2048
