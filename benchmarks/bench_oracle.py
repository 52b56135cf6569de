"""Time of the LP oracle per footfall sequence (a script, not a test).

Run: ``.venv/bin/python benchmarks/bench_oracle.py [--repeat R]``. Each LP is built and
solved from scratch (``oracle.clear_cache()`` before every solve; public API only); the
table gives
the LP size and the median and worst wall time per sequence, and the time of a cold
``rank_sequences`` over every creeping sequence.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import scipy

from creep_env.enumeration import creeping_sequences
from creep_env.geometry import LegGeometry
from creep_env.oracle import clear_cache, optimise_sequence, rank_sequences

CASES: tuple[tuple[int, LegGeometry | None, float, int | None], ...] = (
    (4, None, 0.9, None),
    (4, LegGeometry.default(4), 0.9, None),
    (6, LegGeometry.default(6), 0.9, None),
    (8, LegGeometry.default(8), 0.95, 200),  # a sample of the 5040 sequences
)


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=5, help="solves per sequence (default 5)")
    args = parser.parse_args()
    print(f"LP oracle (scipy {scipy.__version__} HiGHS), {platform.processor() or 'cpu'}")
    print()
    print(
        f"{'legs':>4}  {'geometry':<9}  {'beta':>5}  {'seqs':>5}  {'LP rows x cols':>14}"
        f"  {'median ms':>9}  {'max ms':>7}  {'rank (cold) s':>13}"
    )
    for n, geo, beta, sample in CASES:
        seqs = creeping_sequences(n)
        if sample is not None:
            seqs = seqs[:: max(1, len(seqs) // sample)][:sample]
        per_seq: list[float] = []
        size: tuple[int, int] | None = None
        for s in seqs:
            times = []
            for _ in range(args.repeat):
                clear_cache()  # the LP from scratch
                t0 = time.perf_counter()
                result = optimise_sequence(s, beta, geo)
                times.append(time.perf_counter() - t0)
            per_seq.append(min(times))
            size = size or result.lp_size
        shape = "-" if size is None else f"{size[0]} x {size[1]}"
        if sample is None:
            clear_cache()
            t0 = time.perf_counter()
            rank_sequences(n, beta, geo)
            rank = f"{time.perf_counter() - t0:13.3f}"
        else:
            rank = f"{'(sample)':>13}"
        print(
            f"{n:4d}  {'default' if geo else 'none':<9}  {beta:5.2f}  {len(seqs):5d}"
            f"  {shape:>14}  {1e3 * statistics.median(per_seq):9.2f}"
            f"  {1e3 * max(per_seq):7.2f}  {rank}"
        )


if __name__ == "__main__":
    main()
