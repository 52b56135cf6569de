# Fixed-beta PPO on the hexapod (6 legs, LegGeometry.default(6): hips 2, 0, -2, reach 1),
# ordered encoding, best of three starts within the issue's budget of 1M env steps: the
# working hexapod configuration (results/insects/rounds/10-eighth-round.md, "Eighth round"). It is
# results/insects/configs/ppo_hexapod_budget.yaml (the seventh round) with three starts
# instead of two. Each start is ppo_hexapod_512.yaml (the fifth round, same folder), seed
# from SeedSequence(seed); all three stop at 98,304 steps, and the one whose
# deterministic gait has the highest margin there (the env's reward) is trained on the
# schedules of a 983,040-step run until the budget is spent, at 786,432 steps of its
# own. Chosen over four starts after a pilot at beta 0.95 (seeds 0-9), where both got
# 10 of 10. None of it is computed from the answer.
# Achieves: the wave gait 164253 at >= 0.99 of its optimum in 10 of 10 seeds at each of
# beta 0.85, 0.9, 0.95 (10, 10, 9 of the unused seeds 10-19). Results:
# results/insects/hexapod_eighth/ (its runs are labelled ppo_hexapod_three there).
#   creep train --config configs/ppo_hexapod.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod
algo: ppo
seed: 0
total_steps: 983_040         # in all: 3 x 98,304 + (786,432 - 98,304) (the issue's budget: 1M)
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
restarts:
  candidates: 3              # three starts (seeds from SeedSequence(seed)) ...
  select_at: 98_304          # ... trained for 192 rollouts each, then the best one goes on
  schedule: budget           # on the schedules of all 983,040 steps, cut at 786,432
