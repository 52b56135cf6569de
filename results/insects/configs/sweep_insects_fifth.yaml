# The fifth round of the insect-gait experiment (results/insects/rounds/07-fourth-and-fifth-rounds.md, "Fifth round:
# rollouts of 512"): results/insects/configs/ppo_hexapod_512.yaml (the third round's configuration with
# one-step rollouts of 512 envs instead of 256), ten seeds at each of the issue's three
# duty factors, the done-when check (seed 37 at beta = 0.91, which no other committed
# run used), and one seed each of the same configuration as a contextual policy, on the
# octopod and on the tight body. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_fifth.yaml --max-parallel 1
out: runs/insects_fifth
seeds: [0]
groups:
  - config: results/insects/configs/ppo_hexapod_512.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  # done when: a seed and a duty factor no committed run used
  - config: results/insects/configs/ppo_hexapod_512.yaml
    grid: {env.beta: [0.91]}
    seeds: [37]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.91, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  # the same configuration (one seed each) for one contextual policy over
  # [5/6 + 0.01, 0.98] (12-point grid), on the octopod and on the tight body
  - config: results/insects/configs/ppo_hexapod_512.yaml
    set: {name: ppo_hexapod_512_contextual, env.beta: null, env.beta_range: [0.8433333333333334, 0.98], env.kwargs: {key_actions: free, full_info: false}, eval.n_grid: 12}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: results/insects/configs/ppo_hexapod_512.yaml
    set: {name: ppo_octopod_512, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: results/insects/configs/ppo_hexapod_512.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_512_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
