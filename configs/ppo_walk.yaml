# PPO on creep_env/CreepingGaitWalk-v0 (walking step by step, docs/walk.md): the agent
# lifts and places each foot as the machine walks; evaluation by agents.walk.
# The working configuration (results/walk/rounds/07-working-configuration.md, "PPO, working configuration"):
# results/walk/configs/ppo_walk_tuned.yaml (a discount per unit of time; the std learned
# for the first half of the run, then annealed with the step size following it) with two
# generic changes: the std starts at exp(-1) instead of exp(-0.5), and GAE's lambda is 1
# instead of 0.95 (Monte Carlo advantages, still discounted per unit of time), so the
# first steps of an episode, which set the legs' relative phases for good once the means
# leave the action box, get the whole credit for the scored window's margin.
# Achieves: the periodic crawl 1423 at >= 0.95 of the optimum from the centre start in
# 8 of 10 seeds at beta 0.85 and 10 of 10 at 0.95. Results: results/walk/final/ and
# results/walk/README.md.
#   creep train --config configs/ppo_walk.yaml --seed 0 --set env.beta=0.95
name: ppo_walk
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
  gae_lambda: 1.0      # ppo_walk_tuned.yaml: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  log_std_init: -1.0   # ppo_walk_tuned.yaml: -0.5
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
