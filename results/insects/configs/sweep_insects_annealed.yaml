# The third round of the insect-gait experiment (results/insects/rounds/06-third-round.md, "Third round:
# a late exploration schedule"): results/insects/configs/ppo_hexapod_annealed.yaml, ten seeds at each of the
# issue's three duty factors, the done-when check (seed 31 at beta = 0.87, which no
# other committed run used), and one seed each of the same configuration as a contextual
# policy, on the octopod and on the tight body. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_annealed.yaml --max-parallel 1
out: runs/insects_annealed
seeds: [0]
groups:
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4]
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [5, 6, 7, 8, 9]
  # done when: a seed and a duty factor no committed run used
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.87]}
    seeds: [31]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.87, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  # the same configuration (one seed each) for one contextual policy over
  # [5/6 + 0.01, 0.98] (12-point grid), on the octopod and on the tight body
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    set: {name: ppo_hexapod_annealed_contextual, env.beta: null, env.beta_range: [0.8433333333333334, 0.98], env.kwargs: {key_actions: free, full_info: false}, eval.n_grid: 12}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    set: {name: ppo_octopod_annealed, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_annealed_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
