# The committed experiment (results/README.md): every run of it, resumable.
#   creep sweep results/experiment/configs/sweep_experiment.yaml --max-parallel 2
#   creep compare runs/experiment --out results/experiment
# Runs go to runs/experiment/NAME/GRID_LABEL/seed_K (gitignored); a run counts as
# finished when its evaluation.json exists, so rerunning the command after a crash
# or Ctrl-C runs only what is missing.
out: runs/experiment
seeds: 10
groups:
  # fixed-beta PPO, the best configuration, both encodings
  - config: configs/ppo_ordered.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95]}
  # one contextual policy over beta in [0.76, 0.98], evaluated on a 12-point grid
  - config: configs/ppo_contextual.yaml
    seeds: 5
  # the optimum (no env steps)
  - config: configs/oracle.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95]}
    seeds: 1
  - config: configs/oracle.yaml
    set: {env.beta: null, env.beta_range: [0.76, 0.98]}
    seeds: 1
  # search baselines on the same environment and budget (81,920 env steps)
  - config: configs/random.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95], env.encoding: [ordered, raw]}
    set: {eval.figure: false}
  - config: configs/cma.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95], env.encoding: [ordered, raw]}
    set: {eval.figure: false}
  - config: results/experiment/configs/ppo_raw_baseline.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95]}
  # controls: stable-baselines3's default PPO settings; the best settings with log_std 0,
  # and without target_kl
  - config: results/experiment/configs/ppo_ordered_sb3_defaults.yaml
    grid: {env.beta: [0.80, 0.85, 0.90, 0.95]}
  - config: configs/ppo_ordered.yaml
    grid: {env.beta: [0.80, 0.95], ppo.log_std_init: [0.0]}
  - config: configs/ppo_ordered.yaml
    grid: {env.beta: [0.80, 0.95], ppo.target_kl: [null]}
