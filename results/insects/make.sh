#!/bin/sh
# Regenerates results/insects/ (run from the repository root, after `make test` or
# `make demo` has created .venv): the octopod oracle (creep table --legs 8 and
# octopod.md), the corners of the ordered encoding (corners.md), the insect-gait sweeps
# (runs/insects/, runs/insects_bounded/, runs/insects_annealed/, runs/insects_fourth/,
# runs/insects_fifth/ to runs/insects_eighth/, gitignored;
# finished runs are skipped, so this resumes), the census of the representation,
# comparisons, per-seed tables and gait figures, all pasted into README.md and rounds/*.md (paste.py).
set -e
C=.venv/bin/creep
I=runs/insects
R=results/insects
Q=$R/configs  # this study's configs and sweeps
$C table --legs 8 --top 20 > $R/octopod_table.txt
.venv/bin/python $R/octopod.py > $R/octopod.md
.venv/bin/python $R/corners.py > $R/corners.md
$C sweep $Q/sweep_insects.yaml --max-parallel 1
$C compare $I/ppo_hexapod_baseline $I/ppo_hexapod_raw $I/cma_hexapod $I/random_hexapod \
  $I/oracle_hexapod/beta=0.85 $I/oracle_hexapod/beta=0.9 $I/oracle_hexapod/beta=0.95 \
  --out $R/hexapod_fixed_beta > /dev/null
$C compare $I/ppo_hexapod_contextual $I/oracle_hexapod/default --out $R/hexapod_contextual > /dev/null
$C compare $I/ppo_octopod $I/oracle_octopod --out $R/octopod_ppo > /dev/null
$C evaluate $I/ppo_hexapod_baseline/beta=0.9/seed_0 --out $R/gait_hexapod > /dev/null
$C evaluate $I/ppo_hexapod_contextual/default/seed_0 --beta 0.85 0.9 0.95 \
  --out $R/gait_hexapod_contextual > /dev/null
.venv/bin/python $R/policy_keys.py $I/ppo_hexapod_baseline/*/seed_* $I/ppo_hexapod_contextual/*/seed_* \
  $I/ppo_octopod/*/seed_* > $R/policy_keys.md
# second round (free sort keys, bounded mean; the tight body; the done-when check)
J=runs/insects_bounded
.venv/bin/python $R/census.py > $R/census.md
$C sweep $Q/sweep_insects_bounded.yaml --max-parallel 1
$C compare $J/ppo_hexapod_bounded/beta=0.85 $J/ppo_hexapod_bounded/beta=0.9 \
  $J/ppo_hexapod_bounded/beta=0.95 $J/ppo_hexapod_bounded_clipped_keys \
  $J/oracle_hexapod/beta=0.85 $J/oracle_hexapod/beta=0.9 $J/oracle_hexapod/beta=0.95 \
  --out $R/hexapod_bounded > /dev/null
$C compare $J/ppo_hexapod_bounded/beta=0.88 $J/ppo_hexapod_baseline/beta=0.88 $J/oracle_hexapod/beta=0.88 \
  --out $R/done_when > /dev/null
$C compare $J/ppo_hexapod_bounded_tight $J/oracle_hexapod_tight --out $R/hexapod_tight > /dev/null
$C compare $J/ppo_hexapod_bounded_contextual $J/oracle_hexapod_contextual \
  --out $R/hexapod_bounded_contextual > /dev/null
$C compare $J/ppo_octopod_bounded $J/oracle_octopod --out $R/octopod_bounded > /dev/null
$C evaluate $J/ppo_hexapod_bounded/beta=0.88/seed_23 --out $R/gait_hexapod_bounded > /dev/null
$C evaluate $J/ppo_hexapod_bounded_tight/beta=0.9/seed_0 --out $R/gait_hexapod_tight > /dev/null
.venv/bin/python $R/basin.py $J/ppo_hexapod_bounded/*/seed_* > $R/basin.md
# One round of ten seeds per beta: its sweep, the per-beta comparison, the done-when run
# and its gait figure, the per-seed table, and the contextual, octopod and tight-body
# runs of the same configuration. Arguments: the sweep file, its runs folder, the PPO
# runs' name (the octopod's is ppo_octopod_ + its suffix), the suffix of the outputs,
# the done-when beta and seed, and optionally the seed folders that count (a glob;
# default all).
hexapod_round() {
  S=$1 D=$2 N=$3 X=$4 B=$5 E=$6 G=${7:-seed_*}
  $C sweep $S --max-parallel 1
  $C compare $D/$N/beta=0.85/$G $D/$N/beta=0.9/$G $D/$N/beta=0.95/$G \
    $D/oracle_hexapod/beta=0.85 $D/oracle_hexapod/beta=0.9 $D/oracle_hexapod/beta=0.95 \
    --out $R/hexapod_$X > /dev/null
  $C compare $D/$N/beta=$B $D/oracle_hexapod/beta=$B --out $R/done_when_$X > /dev/null
  $C evaluate $D/$N/beta=$B/seed_$E --out $R/gait_hexapod_$X > /dev/null
  .venv/bin/python $R/seeds.py $D/$N/beta=0.85/$G $D/$N/beta=0.9/$G \
    $D/$N/beta=0.95/$G > $R/seeds_$X.md
  $C compare $D/${N}_contextual $D/oracle_hexapod_contextual \
    --out $R/hexapod_${X}_contextual > /dev/null
  $C compare $D/ppo_octopod_${N#ppo_hexapod_} $D/oracle_octopod --out $R/octopod_$X > /dev/null
  $C compare $D/${N}_tight $D/oracle_hexapod_tight --out $R/hexapod_${X}_tight > /dev/null
}
# third round ($Q/ppo_hexapod_annealed.yaml: annealed exploration std, 256-env one-step
# rollouts): ten seeds per beta, the done-when check (seed 31, beta 0.87), one seed each
# contextual, octopod and tight body
hexapod_round $Q/sweep_insects_annealed.yaml runs/insects_annealed ppo_hexapod_annealed \
  annealed 0.87 31
# after the third round: is the anneal's start the lever at beta = 0.85? (rounds/06-third-round.md, "Is the
# anneal's start the lever")
A=runs/insects_anneal_start
for spec in "t2 0.2 0 1 2 3 4 5 6 7 8 9" "t3 0.3 4 5 8"; do
  set -- $spec
  tag=$1; frac=$2; shift 2
  for s in "$@"; do
    [ -f $A/ppo_hexapod_$tag/seed_$s/evaluation.json ] || nice -n 10 $C train \
      --config $Q/ppo_hexapod_annealed.yaml --seed $s --set env.beta=0.85 \
      --set ppo.log_std_anneal_start=$frac --set name=ppo_hexapod_$tag \
      --out $A/ppo_hexapod_$tag/seed_$s --quiet
  done
done
$C compare $A/ppo_hexapod_t2 $A/ppo_hexapod_t3 --out $R/anneal_start > /dev/null
# fourth round, a negative result ($Q/ppo_hexapod_annealed.yaml with step size 1e-3; rounds/07,
# "Fourth round"): ten seeds at beta 0.85 and 0.9, one at 0.95
F=runs/insects_fourth
$C sweep $Q/sweep_insects_fourth.yaml --max-parallel 1
$C compare $F/ppo_hexapod_lr1e3/beta=0.85 $F/ppo_hexapod_lr1e3/beta=0.9 \
  $F/ppo_hexapod_lr1e3/beta=0.95 \
  $F/oracle_hexapod/beta=0.85 $F/oracle_hexapod/beta=0.9 $F/oracle_hexapod/beta=0.95 \
  --out $R/hexapod_fourth > /dev/null
.venv/bin/python $R/seeds.py $F/ppo_hexapod_lr1e3/beta=0.85/seed_* \
  $F/ppo_hexapod_lr1e3/beta=0.9/seed_* $F/ppo_hexapod_lr1e3/beta=0.95/seed_* \
  > $R/seeds_fourth.md
# fifth round ($Q/ppo_hexapod_512.yaml: the third round's with 512-env rollouts; rounds/07,
# "Fifth round"): ten seeds per beta, the done-when check (seed 37, beta 0.91) and one
# seed each contextual, octopod and tight body
hexapod_round $Q/sweep_insects_fifth.yaml runs/insects_fifth ppo_hexapod_512 fifth 0.91 37
# A round of restarts runs (sixth to eighth): hexapod_round on seeds 0-9, then seeds
# 10-19 that no configuration was chosen on, and every run's choice between its starts.
# Arguments: those of hexapod_round without the seed glob; sets H to the PPO runs.
restarts_round() {
  hexapod_round "$@" 'seed_[0-9]'
  H=$2/$3
  $C compare $H/beta=0.85/seed_1[0-9] $H/beta=0.9/seed_1[0-9] $H/beta=0.95/seed_1[0-9] \
    --out $R/hexapod_$4_unused > /dev/null
  .venv/bin/python $R/restarts.py $H/beta=0.85/seed_*/ $H/beta=0.9/seed_*/ \
    $H/beta=0.95/seed_*/ $H/beta=$5/seed_*/ > $R/restarts_$4.md
}
# sixth round ($Q/ppo_hexapod_restarts.yaml: two starts of the fifth round's
# configuration, the better at 98,304 env steps trained on; rounds/08-sixth-round.md):
# first, what the fifth round's runs played at 98,304 steps; then the round (done-when:
# seed 41, beta 0.93), the timings at 0.95, a trapped gait, and two ablations (one start
# on the kept start's schedule, one start of half the budget)
P=runs/insects_fifth/ppo_hexapod_512
.venv/bin/python $R/at_step.py 98304 $P/beta=0.85/seed_*/ $P/beta=0.9/seed_*/ \
  $P/beta=0.95/seed_*/ > $R/fifth_at_98304.md
restarts_round $Q/sweep_insects_sixth.yaml runs/insects_sixth ppo_hexapod_restarts \
  sixth 0.93 41
.venv/bin/python $R/phases.py $H/beta=0.95/seed_*/ > $R/phases_sixth.md
$C evaluate $H/beta=0.95/seed_3 --out $R/gait_hexapod_sixth_trapped > /dev/null
for abl in 884k half; do
  .venv/bin/python $R/seeds.py runs/insects_sixth/ppo_hexapod_512_$abl/beta=*/seed_*/ \
    > $R/seeds_sixth_$abl.md
done
# seventh round ($Q/ppo_hexapod_budget.yaml: the sixth round's two starts, the kept
# one on the schedules of the whole budget; rounds/09-seventh-round.md): first, where the
# fifth round's runs were at 884,736 steps (the kept start's last step); then the round
# (done-when: seed 53, beta 0.89)
.venv/bin/python $R/at_step.py 884736 $P/beta=0.85/seed_*/ $P/beta=0.9/seed_*/ \
  $P/beta=0.95/seed_*/ > $R/fifth_at_884736.md
restarts_round $Q/sweep_insects_seventh.yaml runs/insects_seventh ppo_hexapod_budget \
  seventh 0.89 53
# eighth round (configs/ppo_hexapod.yaml: the seventh round with three starts; rounds/10,
# "Eighth round"; done-when: seed 61, beta 0.92)
restarts_round $Q/sweep_insects_eighth.yaml runs/insects_eighth ppo_hexapod_three \
  eighth 0.92 61
.venv/bin/python $R/paste.py
