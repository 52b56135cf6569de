# Fixed-beta PPO on the hexapod, raw encoding (the gait formula: phases and placements),
# the settings and budget of ppo_hexapod_baseline.yaml (on the quadruped this encoding fails:
# results/README.md). results/insects/README.md says what PPO finds.
#   creep train --config results/insects/configs/ppo_hexapod_raw.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_raw
algo: ppo
seed: 0
total_steps: 983_040         # 3840 rollouts of 64 envs x 4 steps
env:
  beta: 0.9
  n_legs: 6
  encoding: raw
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
  eval_every: 16384
  checkpoint_every: 262144
  tensorboard: false
