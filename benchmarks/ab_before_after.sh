#!/bin/sh
# The README's "before / now" performance columns: the same benchmarks run alternately
# on an older commit (default 9a4c221, main before the one-kernel engine of issue 9) and
# on this tree, three rounds, so both see the same machine load; take the medians of the
# three rounds. Usage (from the repository root, after `make test` or `make demo` made
# .venv; PYTHON overrides the interpreter, extra arguments go to bench_env.py):
#   sh benchmarks/ab_before_after.sh [BASE_REV] [--quick]
set -e
base_rev=${1:-9a4c221}
[ $# -gt 0 ] && shift
here=$(pwd)
py=${PYTHON:-"$here/.venv/bin/python"}
before=$(mktemp -d)
git worktree add --detach "$before" "$base_rev" >/dev/null
trap 'git worktree remove --force "$before"' EXIT
for round in 1 2 3; do
  for tree in "$before" "$here"; do
    echo "### $tree, round $round"
    (cd "$tree" && PYTHONPATH="$tree" OMP_NUM_THREADS=1 "$py" benchmarks/bench_core.py --repeat 3)
    (cd "$tree" && PYTHONPATH="$tree" OMP_NUM_THREADS=1 "$py" benchmarks/bench_env.py "$@")
  done
done
