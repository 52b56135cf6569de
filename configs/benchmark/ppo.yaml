# Leaderboard (results/benchmark/): PPO, the tuned settings of configs/ppo_ordered.yaml on a
# small budget (32,768 env steps per run). The sweep sets name and env per registered id.
#   creep train --config configs/benchmark/ppo.yaml --seed 0
name: ppo
algo: ppo
seed: 0
total_steps: 32_768
env:
  beta: 0.9
  encoding: ordered
ppo:
  n_envs: 64
  n_steps: 4
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: linear
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -0.5
  target_kl: 0.02
  net_arch: [64, 64]
log:
  eval_every: 2048
  checkpoint_every: 0
  tensorboard: false
eval:
  figure: false
