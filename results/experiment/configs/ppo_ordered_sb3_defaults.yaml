# Fixed-beta PPO, ordered encoding, with stable-baselines3's default PPO settings
# (learning rate 3e-4 constant, log_std_init 0, gamma 0.99, gae_lambda 0.95) on the same
# budget and batch shape as ppo_ordered: the control that shows what the tuned
# values change.
#   creep train --config results/experiment/configs/ppo_ordered_sb3_defaults.yaml --set env.beta=0.95
name: ppo_ordered_sb3_defaults
algo: ppo
seed: 0
total_steps: 81_920
env:
  beta: 0.9
  encoding: ordered
ppo:
  n_envs: 64
  n_steps: 4
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-4
  lr_schedule: constant
  gamma: 0.99
  gae_lambda: 0.95
  log_std_init: 0.0
log:
  eval_every: 2048
  checkpoint_every: 16384
  tensorboard: true
