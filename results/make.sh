#!/bin/sh
# Regenerates everything in results/ (run from the repository root, after `make demo`
# or `make test` has created .venv): the PPO experiment of results/README.md
# (runs/experiment/, gitignored; finished runs are skipped, so this resumes) and the
# hexapod study of results/hexapod/README.md and the insect gaits of results/insects/README.md.
set -e
C=.venv/bin/creep
E=runs/experiment
$C sweep configs/sweep_experiment.yaml --max-parallel 2
$C compare $E --out results/experiment
$C compare $E/ppo_ordered/beta=0.8 $E/ppo_ordered/beta=0.85 $E/ppo_ordered/beta=0.9 \
  $E/ppo_ordered/beta=0.95 $E/ppo_raw_baseline $E/random $E/cma $E/oracle/beta=0.8 \
  $E/oracle/beta=0.85 $E/oracle/beta=0.9 $E/oracle/beta=0.95 --out results/fixed_beta
$C compare $E/ppo_contextual $E/oracle/default --out results/contextual
$C compare $E/ppo_ordered $E/ppo_ordered_sb3_defaults --out results/ablations
$C evaluate $E/ppo_ordered/beta=0.85/seed_0 --out results/gait_fixed_beta
$C evaluate $E/ppo_contextual/default/seed_0 --beta 0.76 0.87 0.98 --out results/gait_contextual
sh results/hexapod/make.sh
sh results/insects/make.sh
# Gaits that follow the body (issue 26; results/bodies/README.md, docs/bodies.md)
sh results/bodies/make.sh
# MuJoCo physics (issue 14; docs/physics.md): optimal gaits walked, Theorem 1 probes,
# the validity map, the physics reward against the kinematic one
P=.venv/bin/python
$P results/physics/walk_table.py --out results/physics/walk_table
$P results/physics/theorem1_probe.py --out results/physics/theorem1_probe
$P results/physics/validity_map.py --out results/physics/validity_map
$P results/physics/reward_rank.py --out results/physics/reward_rank
G="from creep_env.paper import eq78_gait; print(eq78_gait(0.9).to_json())"
$P -c "$G" | $C render - --out results/physics/crawl.mp4 --cycles 1 --width 480 --height 360 \
  --fps 20 --speed 2
$P -c "$G" | $C walk - --robot ant --cycles 1 --video results/physics/ant_crawl.mp4 \
  --width 480 --height 360 --fps 20 --speed 4
# Walking step by step (issue 12; docs/walk.md): the optimum, baselines, free-gait
# search, speed, PPO runs, figures
sh results/walk/make.sh
# The benchmark suite's leaderboard (issue 13; docs/benchmark.md): every algorithm and
# baseline on every formula-based id, 5 seeds, one run at a time (resumable)
$C sweep configs/benchmark/sweep.yaml --max-parallel 1
$P -m agents.leaderboard runs/benchmark --out results/benchmark
# Rediscovery from the raw gait formula (issue 11; results/README.md, "The raw encoding")
sh results/raw/make.sh
