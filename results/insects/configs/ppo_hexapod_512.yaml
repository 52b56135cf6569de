# Fixed-beta PPO on the hexapod (6 legs, LegGeometry.default(6): hips 2, 0, -2, reach 1),
# ordered encoding: the fifth round's configuration (results/insects/rounds/07-fourth-and-fifth-rounds.md, "Fifth
# round"), which finds the oracle's best, the wave gait 164253, at >= 99% of its optimum
# in 27 of 30 seeds; ppo_hexapod.yaml runs three starts of it and keeps the best. It is
# ppo_hexapod_annealed.yaml (the third round: free sort keys, a tanh-bounded mean, the
# std learned for the first 10% of the steps and then annealed from its learned value to
# exp(-6) with the step size following it, one-step rollouts in one minibatch) with
# rollouts of 512 envs instead of 256: half as many updates, each on twice the draws.
# None of it is computed from the answer. The first round's settings are
# ppo_hexapod_baseline.yaml.
#   creep train --config results/insects/configs/ppo_hexapod_512.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_512
algo: ppo
seed: 0
total_steps: 983_040         # 1920 rollouts of 512 envs x 1 step (the issue's budget: 1M)
env:
  beta: 0.9
  n_legs: 6
  encoding: ordered
  kwargs: {key_actions: free}  # only the keys' order matters; no ties at a face
ppo:
  n_envs: 512                # third round (ppo_hexapod_annealed.yaml): 256
  n_steps: 1                 # one-step episodes: a rollout is 512 independent draws
  batch_size: 512            # one minibatch per epoch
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
