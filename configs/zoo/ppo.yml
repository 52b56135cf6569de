# rl_zoo3 hyperparameters for the creep_env tasks (ppo); docs/benchmark.md ("rl_zoo3").
#   python -m rl_zoo3.train --algo ppo --env creep_env/CreepingGait-v0 \
#       --gym-packages creep_env --conf-file configs/zoo/ppo.yml --seed 0
# One-step episodes (a contextual bandit): gamma 0, the return is the reward (the
# walking task, many steps per episode, has gamma 0.99).
# Budgets are small and stated per id; the MuJoCo task walks a machine per episode
# (~0.1 s), so its budget is smaller still. n_timesteps needs the !!float tag (plain
# YAML reads 2e5 as a string).

creep_env/CreepingGait-v0:
  n_envs: 16
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_steps: 16
  batch_size: 64
  n_epochs: 10
  learning_rate: lin_3e-3
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  target_kl: 0.02
  policy_kwargs: "dict(log_std_init=-0.5, net_arch=dict(pi=[64, 64], vf=[64, 64]))"

creep_env/CreepingGaitRaw-v0:
  n_envs: 16
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_steps: 16
  batch_size: 64
  n_epochs: 10
  learning_rate: lin_3e-3
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  target_kl: 0.02
  policy_kwargs: "dict(log_std_init=-0.5, net_arch=dict(pi=[64, 64], vf=[64, 64]))"

creep_env/CreepingGaitContext-v0:
  n_envs: 16
  n_timesteps: !!float 2e5
  policy: MlpPolicy
  n_steps: 16
  batch_size: 64
  n_epochs: 10
  learning_rate: lin_3e-3
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  target_kl: 0.02
  policy_kwargs: "dict(log_std_init=-0.5, net_arch=dict(pi=[64, 64], vf=[64, 64]))"

creep_env/CreepingGaitHexapod-v0:
  n_envs: 16
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_steps: 16
  batch_size: 64
  n_epochs: 10
  learning_rate: lin_3e-3
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  target_kl: 0.02
  policy_kwargs: "dict(log_std_init=-0.5, net_arch=dict(pi=[64, 64], vf=[64, 64]))"

creep_env/CreepingGaitMujoco-v0:
  n_envs: 4
  n_timesteps: !!float 4e3
  policy: MlpPolicy
  n_steps: 8
  batch_size: 32
  n_epochs: 10
  learning_rate: lin_3e-3
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  target_kl: 0.02
  policy_kwargs: "dict(log_std_init=-0.5, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
# Walking step by step: many steps per episode, so a discount (the return is the window's
# minimum margin, paid as decrements).
creep_env/CreepingGaitWalk-v0:
  n_envs: 8
  n_timesteps: !!float 2e5
  policy: MlpPolicy
  n_steps: 128
  batch_size: 256
  n_epochs: 10
  learning_rate: !!float 3e-4
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]))"
