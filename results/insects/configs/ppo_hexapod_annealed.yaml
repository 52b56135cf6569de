# Fixed-beta PPO on the hexapod (6 legs, LegGeometry.default(6): hips 2, 0, -2, reach 1),
# ordered encoding: the third round's configuration (results/insects/rounds/06-third-round.md, "Third
# round"), the wave gait 164253 at >= 99% of its optimum in 7, 9 and 9 of 10 seeds at
# beta 0.85, 0.9, 0.95. It is ppo_hexapod_bounded.yaml (free sort keys, tanh-bounded
# mean) with a late exploration schedule: the std is learned for the first 10% of the
# steps, then annealed from its learned value to exp(-6) (ppo.log_std_anneal_start,
# ppo.log_std_final; the step size follows the std: lr_schedule std), and one-step
# rollouts of 256 envs in one minibatch (as ppo_raw.yaml). ppo_hexapod_512.yaml is the same
# with rollouts of 512 envs. None of it is computed from the answer.
#   creep train --config results/insects/configs/ppo_hexapod_annealed.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_annealed
algo: ppo
seed: 0
total_steps: 983_040         # 3840 rollouts of 256 envs x 1 step (the issue's budget: 1M)
env:
  beta: 0.9
  n_legs: 6
  encoding: ordered
  kwargs: {key_actions: free}  # only the keys' order matters; no ties at a face
ppo:
  n_envs: 256
  n_steps: 1                 # one-step episodes: a rollout is 256 independent draws
  batch_size: 256            # one minibatch per epoch
  n_epochs: 10
  learning_rate: 3.0e-3
  lr_schedule: std           # constant while the std is learned, then proportional to it
  gamma: 0.0
  gae_lambda: 0.0
  normalize_advantage: true
  log_std_init: -0.5         # std 0.61, learned for the first 10% of the steps ...
  log_std_anneal_start: 0.1
  log_std_final: -6.0        # ... then annealed linearly in log to 2.5e-3 (not learned)
  target_kl: 0.02
  net_arch: [64, 64]
  bounded_mean: true         # the Gaussian's mean is tanh-bounded to the box
log:
  eval_every: 16384
  checkpoint_every: 262144
  tensorboard: false
