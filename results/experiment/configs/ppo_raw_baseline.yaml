# The raw-encoding baseline of the first experiment (fails in 40 of 40 runs, results/README.md):
# fixed-beta PPO, raw encoding (the gait formula: phases and placements), same settings
# as ppo_ordered. The optimum is a knife edge here (results/README.md).
#   creep train --config results/experiment/configs/ppo_raw_baseline.yaml --seed 0 --set env.beta=0.85
name: ppo_raw_baseline
algo: ppo
seed: 0
total_steps: 81_920          # 320 rollouts of 64 envs x 4 steps
env:
  beta: 0.9
  encoding: raw
ppo:
  n_envs: 64
  n_steps: 4                 # one-step episodes: a rollout is 256 independent bandit pulls
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-3      # large steps early (the sequence and gap weights saturate) ...
  lr_schedule: linear        # ... and a mean that settles as the step size goes to 0
  gamma: 0.0                 # one-step episodes: the return is the reward
  gae_lambda: 0.0
  normalize_advantage: true  # rewards are ~0.1 strides: normalised advantages set the scale
  log_std_init: -0.5
  target_kl: 0.02
  net_arch: [64, 64]
log:
  eval_every: 2048
  checkpoint_every: 16384
  tensorboard: true
