# Fixed-beta PPO, ordered encoding (footfall order, gap weights, placements).
# creep train --config configs/ppo_ordered.yaml --seed 0 --set env.beta=0.85
name: ppo_ordered
algo: ppo
seed: 0
total_steps: 100_000
env:
  beta: 0.9
  encoding: ordered
ppo:
  n_envs: 64
  n_steps: 4
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.0
  gae_lambda: 0.0
  log_std_init: -0.5
log:
  eval_every: 4096
  checkpoint_every: 32768
