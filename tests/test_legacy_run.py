"""Old run folders still evaluate: ``tests/fixtures/legacy_run`` was written by the
trainer before issue 22 (its ``config.yaml`` is in the old schema); ``creep evaluate``
and ``creep compare`` must read it and give the numbers it recorded."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from creep_env.cli import main

LEGACY = Path(__file__).resolve().parent / "fixtures" / "legacy_run"


def test_legacy_run_evaluates(tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(LEGACY, run)
    assert main(["evaluate", str(run), "--out", str(tmp_path / "ev")]) == 0
    got = json.loads((tmp_path / "ev" / "evaluate.json").read_text(encoding="utf-8"))
    want = json.loads((LEGACY / "evaluation.json").read_text(encoding="utf-8"))
    assert [p["margin"] for p in got["points"]] == [p["margin"] for p in want["points"]]


def test_legacy_run_compares(tmp_path: Path) -> None:
    run = tmp_path / "ppo" / "seed_0"
    shutil.copytree(LEGACY, run)
    assert main(["compare", str(tmp_path / "ppo"), "--out", str(tmp_path / "cmp")]) == 0
    assert any((tmp_path / "cmp").iterdir())


def test_legacy_config_loads_as_a_config_file() -> None:
    from agents.config import config_to_dict, load_config

    cfg = load_config(LEGACY / "config.yaml")  # every section recorded, unused ones too
    assert cfg.algo == "ppo" and cfg.ppo.net_arch == [8]
    assert "offpolicy" not in config_to_dict(cfg)
