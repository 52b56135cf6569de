# The eighth round of the insect-gait experiment (results/insects/rounds/10-eighth-round.md, "Eighth
# round: three starts"): configs/ppo_hexapod.yaml (the seventh round with three
# starts instead of two), seeds 0-9 and 10-19 at each of the issue's three duty
# factors, the done-when check (seed 61 at beta = 0.92, which no other committed run
# used), and one seed each as a contextual policy, on the octopod and on the tight
# body. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_eighth.yaml --max-parallel 2
out: runs/insects_eighth
seeds: [0]
groups:
  # the runs keep the label ppo_hexapod_three (configs/ppo_hexapod.yaml's name when the
  # round was run), so the committed tables and run folders stay as they are
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    set: {name: ppo_hexapod_three}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
  # done when: a seed and a duty factor no committed run used
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.92]}
    set: {name: ppo_hexapod_three}
    seeds: [61]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.92, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  - config: configs/ppo_hexapod.yaml
    set: {name: ppo_hexapod_three_contextual, env.beta: null, env.beta_range: [0.8433333333333334, 0.98], env.kwargs: {key_actions: free, full_info: false}, eval.n_grid: 12}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: configs/ppo_hexapod.yaml
    set: {name: ppo_octopod_three, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: configs/ppo_hexapod.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_three_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
