#!/bin/sh
# Regenerates results/insects/ (run from the repository root, after `make test` or
# `make demo` has created .venv): the octopod oracle (creep table --legs 8 and
# octopod.md), the corners of the ordered encoding (corners.md), pasted into README.md.
set -e
R=results/insects
.venv/bin/creep table --legs 8 --top 20 > $R/octopod_table.txt
.venv/bin/python $R/octopod.py > $R/octopod.md
.venv/bin/python $R/corners.py > $R/corners.md
.venv/bin/python $R/paste.py
