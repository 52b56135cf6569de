# The insect-gait experiment of results/insects/README.md (issue 15), resumable.
#   creep sweep results/insects/configs/sweep_insects.yaml --max-parallel 1
#   creep compare runs/insects/... --out results/insects/...   (results/make.sh)
# Runs go to runs/insects/NAME/GRID_LABEL/seed_K (gitignored). Seeds are listed per
# group: the counts that fitted the session's compute (results/insects/README.md).
out: runs/insects
seeds: [0]
groups:
  # the oracle: the wave gait 164253 (no env steps)
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  # fixed-beta PPO, ordered encoding (the tuned quadruped settings, 983,040 env steps)
  - config: results/insects/configs/ppo_hexapod_baseline.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2]
  # search baselines, same environment and budget
  - config: configs/cma.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    set: {name: cma_hexapod, env.n_legs: 6, total_steps: 983_040, log.eval_every: 16384, eval.figure: false}
    seeds: [0]
  - config: configs/cma.yaml
    grid: {env.beta: [0.85]}
    set: {name: cma_hexapod, env.n_legs: 6, total_steps: 983_040, log.eval_every: 16384, eval.figure: false}
    seeds: [1]
  - config: configs/random.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    set: {name: random_hexapod, env.n_legs: 6, total_steps: 983_040, log.eval_every: 16384, eval.figure: false}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # one contextual policy over [5/6 + 0.01, 0.98]
  - config: results/insects/configs/ppo_hexapod_contextual.yaml
    seeds: [0]
  # octopod (8 legs, LegGeometry.default(8)): the oracle and PPO at beta = 0.9
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: results/insects/configs/ppo_hexapod_baseline.yaml
    set: {name: ppo_octopod, env.n_legs: 8}
    seeds: [0, 1]
  # raw encoding
  - config: results/insects/configs/ppo_hexapod_raw.yaml
    grid: {env.beta: [0.90]}
    seeds: [0]
