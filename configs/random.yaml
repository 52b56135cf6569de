# Baseline: uniform random search on the actions of ppo_ordered.yaml's environment, same
# budget (env steps = evaluated gaits): the floor every learner must beat.
# Achieves: never past 0.891 of the optimum in 81,920 evaluations. Results:
# results/fixed_beta/ and results/README.md.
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
