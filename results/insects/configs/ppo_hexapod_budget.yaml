# Fixed-beta PPO on the hexapod (6 legs, LegGeometry.default(6): hips 2, 0, -2, reach 1),
# ordered encoding, best of two starts within the issue's budget of 1M env steps, on the
# whole budget's schedules (results/insects/rounds/09-seventh-round.md, "Seventh round"). Each start is
# ppo_hexapod_512.yaml (the fifth round), seed from SeedSequence(seed); both stop at 98,304
# steps (the end of the learned-std phase), and the one whose deterministic gait has
# the higher margin there (the env's reward) is trained on until the budget is spent,
# at 884,736 steps of its own: its schedules are those of a 983,040-step run
# (restarts.schedule: budget), so it stops before its anneal ends. The sixth round's
# ppo_hexapod_restarts.yaml compresses them into 884,736 steps instead. None of it is
# computed from the answer.
#   creep train --config results/insects/configs/ppo_hexapod_budget.yaml --seed 0 --set env.beta=0.85
name: ppo_hexapod_budget
algo: ppo
seed: 0
total_steps: 983_040         # in all: 2 x 98,304 + (884,736 - 98,304) (the issue's budget: 1M)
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
  candidates: 2              # two starts (seeds from SeedSequence(seed)) ...
  select_at: 98_304          # ... trained for 192 rollouts each, then the better one goes on
  schedule: budget           # on the schedules of all 983,040 steps, cut at 884,736
