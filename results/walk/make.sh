#!/bin/sh
# Regenerates results/walk/ (docs/walk.md, results/walk/README.md); run from the repository
# root. The PPO runs go to runs/walk/ (gitignored), one at a time.
set -e
P=.venv/bin/python
Q=results/walk/configs  # this study's configs
mkdir -p runs/walk
$P results/walk/optimum.py > results/walk/optimum.json
$P results/walk/baselines.py > results/walk/baselines.json
$P results/walk/search_free_gaits.py --evals 2000 --out results/walk/search_free_gaits.json
$P benchmarks/bench_walk.py > results/walk/bench.txt
/usr/bin/time -f %U -o runs/walk/cma.time nice -n 15 $P results/walk/cma_policy.py --seeds 3 > results/walk/cma.json
for spec in "0.95 0" "0.85 0" "0.95 1" "0.85 1" "0.85 2" "0.95 2" "0.85 3" "0.95 3"; do
  set -- $spec
  tag=b${1#0.}_s$2
  # one run at a time; its CPU seconds (user time) go to runs/walk/$tag.time
  [ -f runs/walk/$tag/evaluation.json ] || \
    /usr/bin/time -f %U -o runs/walk/$tag.time nice -n 15 .venv/bin/creep train \
      --config $Q/ppo_walk_baseline.yaml --seed $2 --set env.beta=$1 --out runs/walk/$tag --quiet
done
[ -f runs/walk/anneal_b95_s0/evaluation.json ] || \
  /usr/bin/time -f %U -o runs/walk/anneal_b95_s0.time nice -n 15 .venv/bin/creep train \
    --config $Q/ppo_walk_baseline.yaml --seed 0 --set env.beta=0.95 --set ppo.log_std_final=-6 \
    --set name=ppo_walk_anneal --out runs/walk/anneal_b95_s0 --quiet
$P results/walk/plot.py runs/walk/b*
# the second configuration, results/walk/configs/ppo_walk_tuned.yaml: 10 seeds at each beta, the done-when
# rerun with the unused seed 10, and the ablation without the step size following the std
mkdir -p runs/walk_tuned
for spec in "0.85 0" "0.95 0" "0.85 1" "0.95 1" "0.85 2" "0.95 2" "0.85 3" "0.95 3" "0.85 4" \
    "0.95 4" "0.85 5" "0.95 5" "0.85 6" "0.95 6" "0.85 7" "0.95 7" "0.85 8" "0.95 8" "0.85 9" \
    "0.95 9" "0.95 10" "0.85 10" "nolr 0.85 2" "nolr 0.95 2"; do
  set -- $spec
  extra=""; pre=""
  if [ "$1" = nolr ]; then extra="--set ppo.lr_schedule=constant"; pre=nolr_; shift; fi
  tag=${pre}b${1#0.}_s$2
  [ -f runs/walk_tuned/$tag/evaluation.json ] || \
    /usr/bin/time -f %U -o runs/walk_tuned/$tag.time nice -n 15 .venv/bin/creep train \
      --config $Q/ppo_walk_tuned.yaml --seed $2 --set env.beta=$1 $extra \
      --out runs/walk_tuned/$tag --quiet
done
$P results/walk/plot.py --out results/walk/tuned runs/walk_tuned/b* runs/walk_tuned/nolr_*
$P results/walk/barrier.py runs/walk_tuned/b* > results/walk/tuned/barrier.json
$P results/walk/noise.py runs/walk_tuned/b85_s0 runs/walk_tuned/b85_s1 runs/walk_tuned/b85_s4 \
  runs/walk_tuned/b95_s0 runs/walk_tuned/b95_s2 --std 0.3 0.35 --scales 0.5 1 --episodes 200 \
  > results/walk/tuned/noise.json
$P results/walk/noise.py runs/walk/b95_s0 runs/walk/b85_s3 > results/walk/noise.json
$P results/walk/video.py eq78 --beta 0.95 --out results/walk/video
$P results/walk/video.py runs/walk/b95_s0 --out results/walk/video
# a third configuration, tried at the end of a session (rounds/06-lower-starting-std.md):
# results/walk/configs/ppo_walk_tuned.yaml with the std started at exp(-1) instead of exp(-0.5)
mkdir -p runs/walk_lowstd
for b in 0.85 0.95; do
  for s in 0 1 2 3 4 5 6 7 8 9 11; do
    tag=b${b#0.}_s$s
    [ -f runs/walk_lowstd/$tag/evaluation.json ] || \
      /usr/bin/time -f %U -o runs/walk_lowstd/$tag.time nice -n 15 .venv/bin/creep train \
        --config $Q/ppo_walk_tuned.yaml --seed $s --set env.beta=$b \
        --set ppo.log_std_init=-1.0 --set name=ppo_walk_lowstd \
        --out runs/walk_lowstd/$tag --quiet
  done
done
$P results/walk/plot.py --out results/walk/lowstd runs/walk_lowstd/b*
# configs/ppo_walk.yaml with GAE lambda 0.99 (rounds/07-working-configuration.md):
# 10 seeds at each beta, the unused seed 12, nine more unused seeds at beta 0.85, and
# the ablation with the second configuration's starting std exp(-0.5)
L=runs/walk_lam99
mkdir -p $L
for spec in "0.85 0" "0.85 1" "0.85 2" "0.85 3" "0.85 4" "0.85 5" "0.85 6" "0.85 7" "0.85 8" \
    "0.85 9" "0.85 12" "0.95 0" "0.95 1" "0.95 2" "0.95 3" "0.95 4" "0.95 5" "0.95 6" "0.95 7" \
    "0.95 8" "0.95 9" "0.95 12" "0.85 13" "0.85 14" "0.85 15" "0.85 16" "0.85 17" "0.85 18" \
    "0.85 19" "0.85 20" "0.85 21" "std05 0.85 0" "std05 0.85 1" "std05 0.85 2"; do
  set -- $spec
  extra=""; pre=""
  if [ "$1" = std05 ]; then extra="--set ppo.log_std_init=-0.5"; pre=std05_; shift; fi
  tag=${pre}b${1#0.}_s$2
  [ -f $L/$tag/evaluation.json ] || \
    /usr/bin/time -f %U -o $L/$tag.time nice -n 15 .venv/bin/creep train \
      --config configs/ppo_walk.yaml --seed $2 --set env.beta=$1 --set ppo.gae_lambda=0.99 \
      $extra --set name=ppo_walk_lam99 --out $L/$tag --quiet
done
$P results/walk/plot.py --out results/walk/lam99 $L/b* $L/std05_*
# the working configuration, configs/ppo_walk.yaml (GAE lambda 1): 10 seeds at each beta,
# the done-when rerun with the unused seed 22, and the ten seeds 12-21 at beta 0.85
mkdir -p runs/walk_final
for spec in "0.85 0" "0.85 1" "0.85 2" "0.85 3" "0.85 4" "0.85 5" "0.85 6" "0.85 7" "0.85 8" \
    "0.85 9" "0.95 0" "0.95 1" "0.95 2" "0.95 3" "0.95 4" "0.95 5" "0.95 6" "0.95 7" "0.95 8" \
    "0.95 9" "0.85 22" "0.95 22" "0.85 12" "0.85 13" "0.85 14" "0.85 15" "0.85 16" "0.85 17" \
    "0.85 18" "0.85 19" "0.85 20" "0.85 21"; do
  set -- $spec
  tag=b${1#0.}_s$2
  [ -f runs/walk_final/$tag/evaluation.json ] || \
    /usr/bin/time -f %U -o runs/walk_final/$tag.time nice -n 15 .venv/bin/creep train \
      --config configs/ppo_walk.yaml --seed $2 --set env.beta=$1 \
      --out runs/walk_final/$tag --quiet
done
$P results/walk/plot.py --out results/walk/final runs/walk_final/b*
$P results/walk/means.py runs/walk_lowstd/b85_s0 runs/walk_lowstd/b85_s4 runs/walk_lowstd/b85_s5 \
  runs/walk_lowstd/b85_s9 $L/b85_s*/ runs/walk_final/b85_s*/ > results/walk/final/means.md
$P results/walk/video.py runs/walk_final/b85_s0 --out results/walk/video
