# The leaderboard of the registered tasks (docs/benchmark.md, results/benchmark/): every
# algorithm and the search baselines on every formula-based id, 5 seeds, one run at a time.
#   creep sweep configs/benchmark/sweep.yaml --max-parallel 1
#   python -m agents.leaderboard runs/benchmark --out results/benchmark
# Each group sets the env section to the id's configuration (creep_env.envs.TASK_KWARGS);
# run folders are runs/benchmark/<id>.<algo>/default/seed_<k>. The search baselines need a
# fixed beta, so they skip CreepingGaitContext-v0; CreepingGaitMujoco-v0 (0.1 s an episode)
# is not on the leaderboard.
out: runs/benchmark
seeds: 5
groups:
  - config: configs/benchmark/cma.yaml
    set: {name: CreepingGait-v0.cma}
  - config: configs/benchmark/cma.yaml
    set: {name: CreepingGaitRaw-v0.cma, env.encoding: raw}
  - config: configs/benchmark/cma.yaml
    set: {name: CreepingGaitHexapod-v0.cma, env.n_legs: 6}
  - config: configs/benchmark/random.yaml
    set: {name: CreepingGait-v0.random}
  - config: configs/benchmark/random.yaml
    set: {name: CreepingGaitRaw-v0.random, env.encoding: raw}
  - config: configs/benchmark/random.yaml
    set: {name: CreepingGaitHexapod-v0.random, env.n_legs: 6}
  - config: configs/benchmark/ppo.yaml
    set: {name: CreepingGait-v0.ppo}
  - config: configs/benchmark/ppo.yaml
    set: {name: CreepingGaitRaw-v0.ppo, env.encoding: raw}
  - config: configs/benchmark/ppo.yaml
    set: {name: CreepingGaitContext-v0.ppo, env.beta: null, env.beta_range: [0.76, 0.98]}
  - config: configs/benchmark/ppo.yaml
    set: {name: CreepingGaitHexapod-v0.ppo, env.n_legs: 6}
  - config: configs/benchmark/a2c.yaml
    set: {name: CreepingGait-v0.a2c}
  - config: configs/benchmark/a2c.yaml
    set: {name: CreepingGaitRaw-v0.a2c, env.encoding: raw}
  - config: configs/benchmark/a2c.yaml
    set: {name: CreepingGaitContext-v0.a2c, env.beta: null, env.beta_range: [0.76, 0.98]}
  - config: configs/benchmark/a2c.yaml
    set: {name: CreepingGaitHexapod-v0.a2c, env.n_legs: 6}
  - config: configs/benchmark/td3.yaml
    set: {name: CreepingGait-v0.td3}
  - config: configs/benchmark/td3.yaml
    set: {name: CreepingGaitRaw-v0.td3, env.encoding: raw}
  - config: configs/benchmark/td3.yaml
    set: {name: CreepingGaitContext-v0.td3, env.beta: null, env.beta_range: [0.76, 0.98]}
  - config: configs/benchmark/td3.yaml
    set: {name: CreepingGaitHexapod-v0.td3, env.n_legs: 6}
  - config: configs/benchmark/sac.yaml
    set: {name: CreepingGait-v0.sac}
  - config: configs/benchmark/sac.yaml
    set: {name: CreepingGaitRaw-v0.sac, env.encoding: raw}
  - config: configs/benchmark/sac.yaml
    set: {name: CreepingGaitContext-v0.sac, env.beta: null, env.beta_range: [0.76, 0.98]}
  - config: configs/benchmark/sac.yaml
    set: {name: CreepingGaitHexapod-v0.sac, env.n_legs: 6}
