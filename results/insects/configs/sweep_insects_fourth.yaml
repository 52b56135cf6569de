# A fourth round of the insect-gait experiment, a negative result (results/insects/rounds/07-fourth-and-fifth-rounds.md,
# "Fourth round: a smaller step size"): results/insects/configs/ppo_hexapod_annealed.yaml with the step
# size 1e-3 instead of 3e-3 (a pilot on the three seeds that failed at beta 0.85 had all
# three find the wave gait), ten seeds at beta 0.85 and 0.9; stopped after one seed at
# 0.95, as 0.9 had already lost the goal. Resumable; finished runs are skipped.
#   creep sweep results/insects/configs/sweep_insects_fourth.yaml --max-parallel 1
out: runs/insects_fourth
seeds: [0]
groups:
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.85, 0.90]}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    set: {name: ppo_hexapod_lr1e3, ppo.learning_rate: 1.0e-3}
  - config: results/insects/configs/ppo_hexapod_annealed.yaml
    grid: {env.beta: [0.95]}
    seeds: [0]
    set: {name: ppo_hexapod_lr1e3, ppo.learning_rate: 1.0e-3}
  - config: configs/oracle.yaml
    grid: {env.beta: [0.85, 0.90, 0.95]}
    set: {name: oracle_hexapod, env.n_legs: 6}
