# Fixed-beta PPO, raw encoding (the action is the gait formula: phases of legs 2-4 and
# the four placements), with the three changes that let PPO reach the crawl
# (results/raw/rounds/01-the-raw-encoding.md, "The raw encoding"); nothing in it comes from the known optimum:
# - the continued margin as the reward (Def. 10 wherever it is finite; the held gait
#   less 2 strides per cycle unsupported where it is -inf);
# - the phases read modulo the cycle instead of clipped to the box edge, where both
#   edges decode to phase 0;
# - an exploration schedule: the policy's log std is not learned but annealed linearly
#   from -2 (std 0.14) to -8 (std 3e-4) over the run. The mean of a Gaussian policy
#   follows the *expected* reward, whose maximiser sits about 1.25 std from a kinked
#   optimum on its gentler side; a learned std shrinks too slowly to close that gap.
# The first experiment's settings are results/experiment/configs/ppo_raw_baseline.yaml.
# Achieves: the crawl at >= 99% of the optimum in 40 of 40 runs (10 seeds at each of beta
# 0.80-0.95, 0.9958 or better, within 299,008 env steps). Results: results/raw/.
#   creep train --config configs/ppo_raw.yaml --seed 0 --set env.beta=0.85
name: ppo_raw
algo: ppo
seed: 0
total_steps: 299_008         # 1168 rollouts of 256 envs x 1 step (the goal's budget: 300k)
env:
  beta: 0.9
  encoding: raw
  kwargs:
    reward: longitudinal_continued   # creep_env.continuation (docs/model.md)
    phase_actions: wrap              # phi = ((a + 1)/2) mod 1, no clipping of phases
ppo:
  n_envs: 256
  n_steps: 1                 # one-step episodes: a rollout is 256 independent bandit pulls
  batch_size: 256            # one minibatch per epoch
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: linear        # the mean settles as the step size goes to 0
  gamma: 0.0                 # one-step episodes: the return is the reward
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -2.0         # std 0.14 in action units (0.07 of a cycle for a phase) ...
  log_std_final: -8.0        # ... annealed linearly to 3.4e-4 (not learned)
  target_kl: 0.02
  net_arch: [64, 64]
log:
  eval_every: 8192
  checkpoint_every: 65536
  tensorboard: false
