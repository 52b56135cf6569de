# Leaderboard (results/benchmark/): A2C (stable-baselines3), 32,768 env steps per run;
# the ppo section's rollout and network settings (A2C takes one gradient step per rollout:
# no batch_size, n_epochs, clip_range or target_kl).
#   creep train --config configs/benchmark/a2c.yaml --seed 0
name: a2c
algo: a2c
seed: 0
total_steps: 32_768
env:
  beta: 0.9
  encoding: ordered
ppo:
  n_envs: 64
  n_steps: 4
  learning_rate: 3.0e-3
  lr_schedule: linear
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -0.5
  net_arch: [64, 64]
log:
  eval_every: 2048
  checkpoint_every: 0
  tensorboard: false
eval:
  figure: false
