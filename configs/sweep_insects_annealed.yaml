# The third round of the insect-gait experiment (results/insects/README.md, "Third round:
# a late exploration schedule"): configs/ppo_hexapod.yaml, ten seeds at each of the
# issue's three duty factors, the done-when check (seed 31 at beta = 0.87, which no
# other committed run used). Resumable; finished runs are skipped.
#   creep sweep configs/sweep_insects_annealed.yaml --max-parallel 1
out: runs/insects_annealed
seeds: [0]
groups:
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4]
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [5, 6, 7, 8, 9]
  # done when: a seed and a duty factor no committed run used
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.87]}
    seeds: [31]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.87, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
