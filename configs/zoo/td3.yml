# rl_zoo3 hyperparameters for the creep_env tasks (td3); docs/benchmark.md ("rl_zoo3").
#   python -m rl_zoo3.train --algo td3 --env creep_env/CreepingGait-v0 \
#       --gym-packages creep_env --conf-file configs/zoo/td3.yml --seed 0
# One-step episodes (a contextual bandit): gamma 0, the return is the reward (the
# walking task, many steps per episode, has gamma 0.99).
# Budgets are small and stated per id; the MuJoCo task walks a machine per episode
# (~0.1 s), so its budget is smaller still. n_timesteps needs the !!float tag (plain
# YAML reads 2e5 as a string).

creep_env/CreepingGait-v0:
  n_timesteps: !!float 2e4
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.0
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

creep_env/CreepingGaitRaw-v0:
  n_timesteps: !!float 2e4
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.0
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

creep_env/CreepingGaitContext-v0:
  n_timesteps: !!float 4e4
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.0
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

creep_env/CreepingGaitHexapod-v0:
  n_timesteps: !!float 2e4
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.0
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

creep_env/CreepingGaitMujoco-v0:
  n_timesteps: !!float 2e3
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 200
  gamma: 0.0
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
# Walking step by step: many steps per episode, so a discount.
creep_env/CreepingGaitWalk-v0:
  n_timesteps: !!float 5e4
  policy: MlpPolicy
  learning_rate: !!float 1e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
