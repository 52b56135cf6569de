#!/bin/sh
# Regenerates the PPO experiment of results/README.md (run from the repository root;
# results/make.sh calls it): the sweep of results/experiment/configs/sweep_experiment.yaml
# (runs/experiment/, gitignored; finished runs are skipped, so this resumes), then the
# comparisons in results/experiment, fixed_beta, contextual, ablations and the gait
# figures in results/gait_fixed_beta and gait_contextual.
set -e
C=.venv/bin/creep
Q=results/experiment/configs  # this study's configs and sweep
E=runs/experiment
$C sweep $Q/sweep_experiment.yaml --max-parallel 2
$C compare $E --out results/experiment
$C compare $E/ppo_ordered/beta=0.8 $E/ppo_ordered/beta=0.85 $E/ppo_ordered/beta=0.9 \
  $E/ppo_ordered/beta=0.95 $E/ppo_raw_baseline $E/random $E/cma $E/oracle/beta=0.8 \
  $E/oracle/beta=0.85 $E/oracle/beta=0.9 $E/oracle/beta=0.95 --out results/fixed_beta
$C compare $E/ppo_contextual $E/oracle/default --out results/contextual
$C compare $E/ppo_ordered $E/ppo_ordered_sb3_defaults --out results/ablations
$C evaluate $E/ppo_ordered/beta=0.85/seed_0 --out results/gait_fixed_beta
$C evaluate $E/ppo_contextual/default/seed_0 --beta 0.76 0.87 0.98 --out results/gait_contextual
