# Fixed-beta PPO on the hexapod (default body), ordered encoding, with the two changes of
# results/insects/rounds/05-second-round.md ("Keys and means inside the box"): the sort keys read without
# saturation (env key_actions: free) and the Gaussian's mean tanh-bounded to the box
# (ppo.bounded_mean), so no coordinate's mean can sit past a face of the box, where the
# clipped samples carry no signal. Everything else is ppo_hexapod_baseline.yaml's.
#   creep train --config results/insects/configs/ppo_hexapod_bounded.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_bounded
algo: ppo
seed: 0
total_steps: 983_040         # 3840 rollouts of 64 envs x 4 steps
env:
  beta: 0.9
  n_legs: 6
  encoding: ordered
  kwargs: {key_actions: free}
ppo:
  n_envs: 64
  n_steps: 4
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: linear
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -0.5
  target_kl: 0.02
  net_arch: [64, 64]
  bounded_mean: true
log:
  eval_every: 16384
  checkpoint_every: 262144
  tensorboard: false
