#!/bin/sh
# Regenerates everything in results/ (run from the repository root, after `make demo`
# or `make test` has created .venv): the PPO experiment of results/README.md
# (runs/experiment/, gitignored; finished runs are skipped, so this resumes) and the
# hexapod study of results/hexapod/README.md and the insect gaits of results/insects/README.md.
set -e
C=.venv/bin/creep
sh results/experiment/make.sh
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
# Rediscovery from the raw gait formula (issue 11; results/raw/rounds/01-the-raw-encoding.md, "The raw encoding")
sh results/raw/make.sh
