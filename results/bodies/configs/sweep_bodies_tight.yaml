# The tight hexapod body at fixed beta (issue 26, item 1;
# results/bodies/rounds/02-tight-config.md): results/bodies/configs/cma_hexapod_tight.yaml, seeds 0-9
# at each of the issue's three duty factors, the done-when check (seed 71 at
# beta = 0.93, which no other committed run used), and the oracle at each beta.
# Resumable; finished runs are skipped.
#   creep sweep results/bodies/configs/sweep_bodies_tight.yaml --max-parallel 1
out: runs/bodies_tight
seeds: [0]
groups:
  - config: results/bodies/configs/cma_hexapod_tight.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  - config: results/bodies/configs/cma_hexapod_tight.yaml
    grid: {env.beta: [0.93]}
    seeds: [71]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.93, 0.95]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
