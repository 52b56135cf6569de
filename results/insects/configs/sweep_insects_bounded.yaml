# The second round of the insect-gait experiment (results/insects/rounds/05-second-round.md, "Keys and
# means inside the box"): PPO with free sort keys and a bounded mean
# (results/insects/configs/ppo_hexapod_bounded.yaml) on the default hexapod body, the check of the issue's
# "done when" (a seed and a beta no other run used, for both hexapod configs), the tight
# body of results/hexapod and one ablation. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_bounded.yaml --max-parallel 1
out: runs/insects_bounded
seeds: [0]
groups:
  # done when: seed 23 at beta = 0.88 (no committed run used either)
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    grid: {env.beta: [0.88]}
    seeds: [23]
  - config: results/insects/configs/ppo_hexapod_baseline.yaml
    grid: {env.beta: [0.88]}
    seeds: [23]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.88, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
  # free keys and a bounded mean at the experiment's three duty factors
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    seeds: [0, 1, 2]
  # two more seeds where the three disagree
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    grid: {env.beta: [0.85, 0.95]}
    seeds: [3, 4]
  # the tight body of results/hexapod (hips 0.5, 0, -0.5, reach 0.5; same-side
  # workspaces overlap by half a stride): another winner
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_bounded_tight, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
    seeds: [0, 1]
  - config: configs/oracle.yaml
    grid: {env.beta: [0.90]}
    set: {name: oracle_hexapod_tight, env.n_legs: 6, env.geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}}
  # ablation: the bounded mean with clipped sort keys
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    grid: {env.beta: [0.90]}
    set: {name: ppo_hexapod_bounded_clipped_keys, env.kwargs: {}}
    seeds: [0, 1]
  # the same two changes for the contextual hexapod policy and the octopod
  - config: results/insects/configs/ppo_hexapod_contextual.yaml
    set: {name: ppo_hexapod_bounded_contextual, ppo.bounded_mean: true, env.kwargs: {full_info: false, key_actions: free}}
  - config: configs/oracle.yaml
    set: {name: oracle_hexapod_contextual, env.n_legs: 6, env.beta: null, env.beta_range: [0.8433333333333334, 0.98]}
  - config: results/insects/configs/ppo_hexapod_bounded.yaml
    set: {name: ppo_octopod_bounded, env.n_legs: 8}
  - config: configs/oracle.yaml
    set: {name: oracle_octopod, env.n_legs: 8}
