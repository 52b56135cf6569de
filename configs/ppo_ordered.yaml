# Fixed-beta PPO, ordered encoding (footfall order, gap weights, placements): the working
# fixed-beta configuration, the tuned settings (fastest to the optimum;
# results/experiment/configs/ppo_ordered_sb3_defaults.yaml is the control).
# Achieves: the crawl 1423 at beta - 3/4 in 39 of 40 runs (10 seeds at each of beta 0.80,
# 0.85, 0.90, 0.95), 0.3-0.4 s to 99% of the optimum. Results: results/fixed_beta/;
# why these values, and what each changes: results/experiment/rounds/04-what-makes-ppo-work.md ("What makes PPO work").
#   creep train --config configs/ppo_ordered.yaml --seed 0 --set env.beta=0.85
name: ppo_ordered
algo: ppo
seed: 0
total_steps: 81_920          # 320 rollouts of 64 envs x 4 steps
env:
  beta: 0.9
  encoding: ordered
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
  log_std_init: -0.5         # std 0.61; with log_std 0 more seeds settle in the equal-gap crawl
  target_kl: 0.02            # stop an update's epochs early: exact and faster at this step size
  net_arch: [64, 64]
log:
  eval_every: 2048
  checkpoint_every: 16384
  tensorboard: true
