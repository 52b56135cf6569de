# Leaderboard (results/benchmark/): the cma search baseline, 32,768 env steps per run
# (fixed beta only: it searches one gait, so it does not run on CreepingGaitContext-v0).
#   creep baseline cma --config configs/benchmark/cma.yaml --seed 0
name: cma
algo: cma
seed: 0
total_steps: 32_768
env:
  beta: 0.9
  encoding: ordered
log:
  eval_every: 2048
eval:
  figure: false
