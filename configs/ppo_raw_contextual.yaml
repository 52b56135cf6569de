# Contextual PPO, raw encoding: one policy for every duty factor in [0.76, 0.98]
# (observation: beta), evaluated on a 12-point grid (results/raw/rounds/01-the-raw-encoding.md, "The raw
# encoding", "Contextual raw policy"). The settings of configs/ppo_raw.yaml (continued
# margin, wrapped phases, annealed exploration std) with four changes, none from the
# known answer:
# - ReLU hidden units instead of tanh: a tanh net's mean gait is bowed over beta (the
#   phases of legs 3 and 4 1e-3 cycles early at the ends of the range while the middle
#   crosses the cliff), a ReLU net's is straight (results/raw/bow.py);
# - the step size follows the exploration std (ppo.lr_schedule: std) ...
# - ... and the value net has its own, larger step size (ppo.vf_learning_rate);
# - four times the fixed-beta budget.
# The first configuration (0 of 5) is results/raw/configs/ppo_raw_contextual_first.yaml.
# Achieves: within 2% of the optimum at all 12 grid points in 5 of 5 seeds (worst 0.9835,
# at beta 0.76). Results: results/raw/contextual/.
#   creep train --config configs/ppo_raw_contextual.yaml --seed 0
name: ppo_raw_contextual
algo: ppo
seed: 0
total_steps: 1_198_080       # 4680 rollouts of 256 envs x 1 step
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
  lr_schedule: std           # proportional to the exploration std (3e-3 -> 7.4e-6)
  vf_learning_rate: 1.0e-2   # the value net's own step size, decayed linearly to 0
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -2.0
  log_std_final: -8.0        # std 0.14 -> 3.4e-4, as configs/ppo_raw.yaml
  target_kl: 0.02
  net_arch: [64, 64]
  activation_fn: relu
log:
  eval_every: 16384
  checkpoint_every: 65536
  tensorboard: false
eval:
  n_grid: 12
