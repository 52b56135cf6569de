# The seventh round of the insect-gait experiment (results/insects/rounds/09-seventh-round.md, "Seventh
# round: two starts on the budget's schedules"): results/insects/configs/ppo_hexapod_budget.yaml (the
# sixth round's two starts, the kept one on the schedules of the whole 983,040-step
# budget instead of its own 884,736 steps), seeds 0-9 and 10-19 at each of the issue's
# three duty factors, the done-when check (seed 53 at beta = 0.89, which no other
# committed run used), and one seed each as a contextual policy, on the octopod and on
# the tight body. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_seventh.yaml --max-parallel 2
out: runs/insects_seventh
seeds: [0]
groups:
  - config: results/insects/configs/ppo_hexapod_budget.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
  # done when: a seed and a duty factor no committed run used
  - config: results/insects/configs/ppo_hexapod_budget.yaml
    grid: {env.beta: [0.89]}
    seeds: [53]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.89, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  - config: results/insects/configs/ppo_hexapod_budget.yaml
    set: {name: ppo_hexapod_budget_contextual, env.beta: null, env.beta_range: [0.8433333333333334, 0.98], env.kwargs: {key_actions: free, full_info: false}, eval.n_grid: 12}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: results/insects/configs/ppo_hexapod_budget.yaml
    set: {name: ppo_octopod_budget, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
  - config: results/insects/configs/ppo_hexapod_budget.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_budget_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
