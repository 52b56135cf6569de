"""Run every ``benchmarks/bench_*.py`` script in turn and print its output.

Run: ``.venv/bin/python benchmarks/run_all.py [NAME ...]`` (names such as ``core``
select ``bench_core.py``; default: all). Exits non-zero if any script fails.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def scripts(names: list[str]) -> list[Path]:
    """The benchmark scripts to run, in name order."""
    found = sorted(HERE.glob("bench_*.py"))
    if not names:
        return found
    chosen = [p for p in found if p.stem.removeprefix("bench_") in names or p.stem in names]
    missing = (
        set(names) - {p.stem.removeprefix("bench_") for p in chosen} - {p.stem for p in chosen}
    )
    if missing:
        raise SystemExit(
            f"no benchmark named {', '.join(sorted(missing))}; have "
            f"{', '.join(p.stem for p in found)}"
        )
    return chosen


def main() -> int:
    """Run the scripts one after the other (never in parallel: they time themselves)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("names", nargs="*", help="benchmarks to run (default: all)")
    args = parser.parse_args()
    failed: list[str] = []
    for path in scripts(args.names):
        print(f"=== {path.name} ===", flush=True)
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, str(path)], cwd=HERE.parent, check=False)
        print(f"=== {path.name}: exit {proc.returncode}, {time.perf_counter() - t0:.1f} s ===")
        print(flush=True)
        if proc.returncode:
            failed.append(path.name)
    if failed:
        print(f"failed: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
