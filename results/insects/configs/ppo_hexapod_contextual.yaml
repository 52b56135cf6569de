# Contextual PPO on the hexapod (default body, ordered encoding): one policy for every
# duty factor in [5/6 + 0.01, 0.98] (observation: beta), evaluated on a 12-point grid;
# the tuned settings of ppo_contextual.yaml with the budget of ppo_hexapod_baseline.yaml.
#   creep train --config results/insects/configs/ppo_hexapod_contextual.yaml --seed 0
name: ppo_hexapod_contextual
algo: ppo
seed: 0
total_steps: 983_040         # 3840 rollouts of 64 envs x 4 steps
env:
  beta_range: [0.8433333333333334, 0.98]
  n_legs: 6
  encoding: ordered
  kwargs: {full_info: false}   # no oracle LPs for the info of each episode's new beta
ppo:
  n_envs: 64
  n_steps: 4
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: linear
  gamma: 0.0
  gae_lambda: 0.0
  log_std_init: -0.5
  target_kl: 0.02
log:
  eval_every: 16384
  checkpoint_every: 262144
  tensorboard: false
eval:
  n_grid: 12
