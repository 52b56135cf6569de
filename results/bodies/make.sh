#!/bin/sh
# Regenerates results/bodies/ (run from the repository root, after `make test` or `make
# demo` has created .venv): the tight-body diagnosis (rounds/tight_diagnosis.md), the
# oracle map of the hexapod body law (oracle_map.md), the tight-body sweep
# (runs/bodies_tight/, gitignored; finished runs are skipped, so this resumes) and its
# comparison (tight_cma/, pasted into rounds/02-tight-config.md).
set -e
C=.venv/bin/creep
P=.venv/bin/python
R=results/bodies
T=runs/bodies_tight
$P $R/rounds/tight_diagnosis.py > $R/rounds/tight_diagnosis.md
$P $R/oracle_map.py > $R/oracle_map.md
$C sweep results/bodies/configs/sweep_bodies_tight.yaml --max-parallel 1
$C compare $T/cma_hexapod_tight/beta=0.85 $T/cma_hexapod_tight/beta=0.9 \
  $T/cma_hexapod_tight/beta=0.95 $T/cma_hexapod_tight/beta=0.93 \
  $T/oracle_hexapod_tight/beta=0.85 $T/oracle_hexapod_tight/beta=0.9 \
  $T/oracle_hexapod_tight/beta=0.93 $T/oracle_hexapod_tight/beta=0.95 \
  --out $R/tight_cma > /dev/null
$C sweep results/bodies/configs/sweep_bodies_tight_long.yaml --max-parallel 1
$C compare runs/bodies_tight_long/cma_hexapod_tight_393k/beta=0.95 --out $R/tight_cma_393k > /dev/null
