# PPO on creep_env/CreepingGaitWalk-v0 (walking step by step, docs/walk.md): the agent
# lifts and places each foot as the machine walks; evaluation by agents.walk.
#   creep train --config results/walk/configs/ppo_walk_baseline.yaml --seed 0 --set env.beta=0.95
# The first experiment (results/walk/rounds/03-first-configuration.md, "The baseline runs"): a discount per
# decision and a learned exploration std; 0 of 8 seeds reach 0.95 of the optimum. The
# working configuration is configs/ppo_walk.yaml.
name: ppo_walk_baseline
algo: ppo
seed: 0
total_steps: 5_000_000
env:
  id: creep_env/CreepingGaitWalk-v0
  beta: 0.9
  kwargs:
    start: center      # every foot mid-workspace: all in phase, the agent must break symmetry
ppo:
  n_envs: 64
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
log:
  eval_every: 100_000
  checkpoint_every: 500_000
  tensorboard: false
eval:
  success_fraction: 0.95   # the goal of issue 12: periodic 1423 at >= 0.95 of the optimum
  figure: false
