# Baseline: CMA-ES on the actions of ppo_ordered.yaml's environment, same budget (env
# steps = evaluated gaits), to show what a black-box optimiser does on one fixed beta.
# Achieves: the optimum beta - 3/4 in 80 of 80 runs (both encodings) after about 2,000
# env steps. Results: results/fixed_beta/ and results/README.md.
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
