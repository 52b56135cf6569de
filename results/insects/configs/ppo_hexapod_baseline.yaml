# The first round's fixed-beta PPO on the hexapod (6 legs, LegGeometry.default(6): hips
# 2, 0, -2, reach 1), ordered encoding: the quadruped's tuned settings of ppo_ordered.yaml
# unchanged, with the budget of issue 15 (at most 1M env steps). It does not find the
# wave gait 164253 (results/insects/README.md); configs/ppo_hexapod.yaml does. Its runs
# are runs/insects/ppo_hexapod_baseline/...; the first round's committed tables call them
# ppo_hexapod (this file's name until the configs/ reorganisation).
#   creep train --config results/insects/configs/ppo_hexapod_baseline.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_baseline
algo: ppo
seed: 0
total_steps: 983_040         # 3840 rollouts of 64 envs x 4 steps
env:
  beta: 0.9
  n_legs: 6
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
  eval_every: 16384
  checkpoint_every: 262144
  tensorboard: false
