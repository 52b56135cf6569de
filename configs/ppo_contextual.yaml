# Contextual PPO: one policy for every duty factor in [0.76, 0.98] (observation: beta),
# ordered encoding, evaluated on a 12-point grid: the working contextual configuration.
# Achieves: the optimum beta - 3/4 at all 12 grid points in 5 of 5 seeds. Results:
# results/contextual/ and results/README.md.
#   creep train --config configs/ppo_contextual.yaml --seed 0
name: ppo_contextual
algo: ppo
seed: 0
total_steps: 163_840        # 640 rollouts of 64 envs x 4 steps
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
  log_std_init: -0.5
  target_kl: 0.02
log:
  eval_every: 2048
  checkpoint_every: 16384
eval:
  n_grid: 12
