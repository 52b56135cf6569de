#!/bin/sh
# Regenerates every table in results/hexapod/ (run from the repository root).
set -e
for g in default wide long_reach close; do
  .venv/bin/creep table --legs 6 --geometry results/hexapod/geometry_$g.json --beta 0.85 0.9 0.95 \
    > results/hexapod/table_$g.txt
done
.venv/bin/creep table --legs 6 --geometry results/hexapod/geometry_default.json --beta 0.9 --json \
  > results/hexapod/table_default_0.9.json
.venv/bin/creep table --legs 6 --geometry none --beta 0.9 --top 3 > results/hexapod/table_no_geometry.txt
