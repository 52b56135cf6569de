# PPO on creep_env/CreepingGaitWalk-v0 (walking step by step, docs/walk.md).
#   python -m agents.walk train --config configs/walk/ppo_walk.yaml --seed 0 --beta 0.95 --out runs/walk/b95_s0
# (in configs/walk/ because `creep train` loads every configs/*.yaml as a gait-design config)
name: ppo_walk
total_steps: 5_000_000
n_envs: 64
eval_every: 100_000
env:
  beta: 0.9
  start: center        # every foot mid-workspace: all in phase, the agent must break symmetry
ppo:
  n_steps: 128         # 64 x 128 = 8192 decisions per rollout (~270 episodes)
  batch_size: 1024
  n_epochs: 5
  learning_rate: 3.0e-4
  gamma: 0.99          # below 1: a later fall costs less, which is the first signal PPO gets
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  log_std_init: -0.5
  net_arch: [64, 64]
