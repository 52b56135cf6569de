# The sixth round of the insect-gait experiment (results/insects/rounds/08-sixth-round.md, "Sixth round:
# best of two starts"): results/insects/configs/ppo_hexapod_restarts.yaml (two starts of the fifth round's
# configuration, the better at 98,304 env steps trained on, 983,040 env steps in all),
# ten seeds at each of the issue's three duty factors, ten more (10-19) that no earlier
# round used, the done-when check (seed 41 at beta = 0.93, which no other committed run
# used), one seed each of the same configuration as a contextual policy, on the octopod
# and on the tight body, and two ablations. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_sixth.yaml --max-parallel 2
out: runs/insects_sixth
seeds: [0]
groups:
  - config: results/insects/configs/ppo_hexapod_restarts.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
  # done when: a seed and a duty factor no committed run used
  - config: results/insects/configs/ppo_hexapod_restarts.yaml
    grid: {env.beta: [0.93]}
    seeds: [41]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.93, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  # the same configuration (one seed each) for one contextual policy over
  # [5/6 + 0.01, 0.98] (12-point grid), on the octopod and on the tight body
  - config: results/insects/configs/ppo_hexapod_restarts.yaml
    set: {name: ppo_hexapod_restarts_contextual, env.beta: null, env.beta_range: [0.8433333333333334, 0.98], env.kwargs: {key_actions: free, full_info: false}, eval.n_grid: 12}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: results/insects/configs/ppo_hexapod_restarts.yaml
    set: {name: ppo_octopod_restarts, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: results/insects/configs/ppo_hexapod_restarts.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_restarts_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  # ablations at beta 0.9 and 0.95, seeds 0-9: one start on the kept start's schedule
  # (884,736 steps, no selection), and one start of half the budget (two of them would
  # be plain restarts without selection early)
  - config: results/insects/configs/ppo_hexapod_512.yaml
    grid: {env.beta: [0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    set: {name: ppo_hexapod_512_884k, total_steps: 884736}
  - config: results/insects/configs/ppo_hexapod_512.yaml
    grid: {env.beta: [0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    set: {name: ppo_hexapod_512_half, total_steps: 491520}
