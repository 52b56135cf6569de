# The tight hexapod body at fixed beta with three times the CMA-ES budget of
# results/bodies/configs/sweep_bodies_tight.yaml (393,216 env steps, still under the issue's 1M):
# results/bodies/configs/cma_hexapod_tight.yaml, seeds 0-9 at each of the issue's three duty factors,
# and the done-when check (seed 71 at beta = 0.93). Chosen after the 131,072-step sweep
# (8, 7, 4 of 10) and one pilot (seed 1 at beta 0.95: the optimum at 262,152 steps with
# the full budget, where 131,072 had ended in 163254). Resumable.
#   creep sweep results/bodies/configs/sweep_bodies_tight_long.yaml --max-parallel 2
out: runs/bodies_tight_long
seeds: [0]
groups:
  - config: results/bodies/configs/cma_hexapod_tight.yaml
    grid: {env.beta: [0.95, 0.85, 0.90]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    set: {name: cma_hexapod_tight_393k, total_steps: 393_216, log.eval_every: 16384}
  - config: results/bodies/configs/cma_hexapod_tight.yaml
    grid: {env.beta: [0.93]}
    seeds: [71]
    set: {name: cma_hexapod_tight_393k, total_steps: 393_216, log.eval_every: 16384}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.93, 0.95]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
