"""Issue 22's shape of the trainer, kept: ``agents/train.py`` is one short path and no
function in ``agents/`` runs over 60 lines (a longer one is a second job to split out)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MAX_FUNCTION_LINES = 60
MAX_TRAIN_LINES = 350


def test_train_py_is_short() -> None:
    lines = (ROOT / "agents" / "train.py").read_text(encoding="utf-8").count("\n")
    assert lines <= MAX_TRAIN_LINES


def test_no_function_in_agents_is_over_60_lines() -> None:
    long = []
    for path in sorted((ROOT / "agents").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                size = (node.end_lineno or node.lineno) - node.lineno + 1
                if size > MAX_FUNCTION_LINES:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({size})")
    assert not long, long
