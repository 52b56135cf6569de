"""The README stays a front page: at most 5 KB, and its command table lists every
``creep`` command (issue 9's house-keeping rules)."""

from __future__ import annotations

import argparse
from pathlib import Path

from creep_env.cli import build_parser

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_at_most_5_kb() -> None:
    size = README.stat().st_size
    assert size <= 5000, f"README.md is {size} bytes; move details to docs/"


def test_readme_command_table_names_every_command() -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    table = README.read_text().split("## Command line", 1)[1].split("\n## ", 1)[0]
    missing = [
        name for name in sub.choices if f"creep {name}" not in table and f"/ {name}" not in table
    ]
    assert not missing, f"commands missing from the README's table: {missing}"
    assert "creep demo" in table
