"""One writer of the Markdown tables the package prints (leaderboard, score references).

Measured against the library route, ``pandas.DataFrame.to_markdown``: it needs
``tabulate`` (not installed, a new dependency), pads columns to equal width (so every
committed table would change), and our cells are already formatted strings ("0.912
[0.881, 0.934]"), so a DataFrame adds nothing but its import (~0.5 s). This module is
the one place that knows the header / separator / row layout.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["markdown_table"]


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """A GitHub Markdown table: ``header``, a ``| --- |`` separator, one line per row
    (cells ``str()``-ed, taken as Markdown: escape a literal ``|`` as ``\\|``), ending in a
    newline. A row whose length is not the header's is a ``ValueError``."""
    n = len(header)
    lines = [f"| {' | '.join(header)} |", "| " + " | ".join(["---"] * n) + " |"]
    for k, row in enumerate(rows):
        if len(row) != n:
            raise ValueError(f"row {k} has {len(row)} cells, the header {n}")
        lines.append(f"| {' | '.join(str(c) for c in row)} |")
    return "\n".join(lines) + "\n"
