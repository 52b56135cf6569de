# Leaderboard (results/benchmark/): TD3 (stable-baselines3), 4,096 env steps per run from 4
# envs, one gradient step per vector step (1,024 updates: off-policy updates are costly).
#   creep train --config configs/benchmark/td3.yaml --seed 0
name: td3
algo: td3
seed: 0
total_steps: 4_096
env:
  beta: 0.9
  encoding: ordered
offpolicy:
  n_envs: 4
  learning_rate: 1.0e-3
  learning_starts: 256
  batch_size: 256
  gradient_steps: 1
  gamma: 0.0
  net_arch: [64, 64]
  buffer_size: 300000
  action_noise: 0.1
log:
  eval_every: 256
  checkpoint_every: 0
  tensorboard: false
eval:
  figure: false
