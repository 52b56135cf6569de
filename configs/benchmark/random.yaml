# Leaderboard (results/benchmark/): the random search baseline, 32,768 env steps per run
# (fixed beta only: it searches one gait, so it does not run on CreepingGaitContext-v0).
#   creep baseline random --config configs/benchmark/random.yaml --seed 0
name: random
algo: random
seed: 0
total_steps: 32_768
env:
  beta: 0.9
  encoding: ordered
baseline:
  batch_size: 256
log:
  eval_every: 2048
eval:
  figure: false
