#!/bin/sh
# Regenerates every file in results/hexapod/ (run from the repository root): the text
# tables of each body, the full JSON table of the default body at beta = 0.9, the
# no-geometry table, and summary.md (pasted into README.md).
set -e
for f in results/hexapod/geometry_*.json; do  # default compact wide long_reach close
  g=${f#results/hexapod/geometry_}; g=${g%.json}
  .venv/bin/creep table --legs 6 --geometry "$f" --beta 0.85 0.9 0.95 > results/hexapod/table_$g.txt
done
.venv/bin/creep table --legs 6 --geometry results/hexapod/geometry_default.json --beta 0.9 --json \
  > results/hexapod/table_default_0.9.json
.venv/bin/creep table --legs 6 --geometry none --beta 0.9 --top 3 > results/hexapod/table_no_geometry.txt
.venv/bin/python results/hexapod/summarise.py > results/hexapod/summary.md
# README.md carries a pasted copy of summary.md between its BEGIN/END markers: warn if stale.
awk '/<!-- END summary.md -->/{p=0} p{print} /<!-- BEGIN summary.md -->/{p=1}' results/hexapod/README.md \
  | cmp -s - results/hexapod/summary.md \
  || echo "make.sh: results/hexapod/README.md's copy of summary.md is out of date: paste it again" >&2
