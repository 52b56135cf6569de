# The first contextual raw configuration (0 of 5; results/raw/rounds/01-the-raw-encoding.md, "The raw encoding",
# rows ppo_raw_contextual of results/raw/compare.md): one policy for every duty factor in
# [0.76, 0.98] (observation: beta), evaluated on a 12-point grid; the settings of
# configs/ppo_raw.yaml (continued margin, wrapped phases, annealed exploration) over
# twice its budget. configs/ppo_raw_contextual.yaml is the configuration that works.
# Its runs are runs/raw/ppo_raw_contextual_first/...; the committed tables (results/raw/
# compare.md) call them ppo_raw_contextual (this file's name until the configs/
# reorganisation).
#   creep train --config results/raw/configs/ppo_raw_contextual_first.yaml --seed 0 --out runs/first/seed_0
name: ppo_raw_contextual_first
algo: ppo
seed: 0
total_steps: 599_040         # 2340 rollouts of 256 envs x 1 step
env:
  beta_range: [0.76, 0.98]
  encoding: raw
  kwargs:
    reward: longitudinal_continued
    phase_actions: wrap
ppo:
  n_envs: 256
  n_steps: 1
  batch_size: 256
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: linear
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -2.0
  log_std_final: -9.5         # lower than ppo_raw.yaml: the optimum at beta 0.76 is 0.01
  target_kl: 0.02
  net_arch: [64, 64]
log:
  eval_every: 16384
  checkpoint_every: 65536
  tensorboard: false
eval:
  n_grid: 12
