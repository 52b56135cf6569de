#!/bin/sh
# Issue 11, rediscovery from the raw gait formula (results/raw/rounds/01-the-raw-encoding.md, "The raw
# encoding"). Run from the repository root (results/make.sh calls it). Finished runs in
# runs/raw/ (gitignored) are skipped, so this resumes.
set -e
C=.venv/bin/creep
P=.venv/bin/python
R=runs/raw
K=runs/raw_contextual
Q=results/raw/configs  # this study's configs and sweeps
$C sweep $Q/sweep_raw.yaml --max-parallel 2
$C sweep $Q/sweep_raw_contextual.yaml --max-parallel 2
$C compare $K --out results/raw/contextual
$C compare $R --out results/raw
$P results/raw/figures.py
$P results/raw/census.py > results/raw/census.md
$C evaluate $R/ppo_raw/beta=0.9/seed_0 --out results/raw/gait
$C evaluate $R/ppo_raw_contextual_first/default/seed_0 --beta 0.76 0.87 0.98 --out results/raw/gait_contextual
$C evaluate "$R/ppo_raw_contextual_first/log_std_final=-6.0/seed_0" --out results/raw/gait_contextual_std6
$P results/raw/kink.py "$R/ppo_raw/beta=0.9,log_std_final=None"/seed_* $R/ppo_raw/beta=0.9/seed_* \
  > results/raw/kink.md
$P results/raw/bow.py --every 3 "$K/ppo_raw_contextual/activation_fn=tanh/seed_0" \
  $K/ppo_raw_contextual/default/seed_0 > results/raw/bow.md
$P results/raw/kink.py --beta 0.76 $K/ppo_raw_contextual/default/seed_* > results/raw/kink_076.md
$C evaluate $K/ppo_raw_contextual/default/seed_0 --out results/raw/gait_contextual_relu
