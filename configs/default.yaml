# The main job (`creep demo`, `make demo`): one contextual PPO policy for every duty
# factor in [0.76, 0.98], ordered encoding, the settings of configs/ppo_contextual.yaml.
# It is evaluated on a 12-point grid and compared with the analytic optimum beta - 3/4
# (the oracle run). About 2 minutes on 2 cores.
# Achieves: what ppo_contextual.yaml does (beta - 3/4 at all 12 grid points in 5 of 5
# seeds). Results: results/contextual/ and results/README.md.
#   creep demo                       (= creep demo --config default --seed 0)
name: default
algo: ppo
seed: 0
total_steps: 163_840
env:
  beta_range: [0.76, 0.98]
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
  eval_every: 4096
  checkpoint_every: 32768
  tensorboard: true
eval:
  n_grid: 12
