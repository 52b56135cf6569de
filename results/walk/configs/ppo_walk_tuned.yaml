# The walking env's second PPO configuration (results/walk/rounds/05-second-configuration.md, "PPO, second
# configuration"): results/walk/configs/ppo_walk_baseline.yaml with a discount per unit of time
# instead of per decision, and an exploration std that is learned for the first half of
# the run and then annealed, with the step size following it down. 3 of 10 seeds at
# beta 0.85, 5 of 10 at 0.95; configs/ppo_walk.yaml starts the std lower and credits
# decisions over a longer horizon.
#   creep train --config results/walk/configs/ppo_walk_tuned.yaml --seed 0 --set env.beta=0.95
name: ppo_walk_tuned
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
  lr_schedule: std     # constant while the std is learned, then proportional to it
  gamma: 0.98          # per time unit (discount_per_time), ~0.99 per decision at 2 decisions per time unit
  discount_per_time: true   # gamma ** dt between decisions dt apart (semi-Markov)
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  log_std_init: -0.5
  log_std_final: -6.0       # std exp(-6) = 0.0025 at the end
  log_std_anneal_start: 0.5 # learned for the first half, annealed from there
  net_arch: [64, 64]
log:
  eval_every: 100_000
  checkpoint_every: 500_000
  tensorboard: false
eval:
  success_fraction: 0.95   # the goal of issue 12: periodic 1423 at >= 0.95 of the optimum
  figure: false
