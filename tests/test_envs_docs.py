"""The examples of docs/environment.md run as written (the training one shortened)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "environment.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)


def test_doc_examples_run(capsys: pytest.CaptureFixture[str]) -> None:
    blocks = [b for b in _blocks() if "stable_baselines3" not in b]
    assert len(blocks) >= 3
    namespace: dict[str, Any] = {}
    for block in blocks:
        exec(compile(block, str(DOC), "exec"), namespace)
    out = capsys.readouterr().out
    assert "reward=" in out
    assert namespace["reward"] == pytest.approx(0.15, abs=1e-12)  # the Eq. 78 example


@pytest.mark.train
def test_doc_sb3_example_runs() -> None:
    pytest.importorskip("stable_baselines3")
    (block,) = [b for b in _blocks() if "stable_baselines3" in b]
    assert "total_timesteps=20_000" in block
    namespace: dict[str, Any] = {}
    exec(compile(block.replace("20_000", "1024"), str(DOC), "exec"), namespace)
    gait = namespace["gait"]
    assert gait.n_legs == 4 and gait.is_creeping
