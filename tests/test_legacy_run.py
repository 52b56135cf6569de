"""Old run folders still evaluate: ``tests/fixtures/legacy_run`` and
``legacy_run_late`` were written by the trainer before issue 22 (their ``config.yaml``
is in the old schema; the second is the hexapod config's late exploration schedule with
the value net's own step size); ``creep evaluate`` and ``creep compare`` must read them,
without a warning, and give the numbers they recorded.

No model file is kept in git: ``_run_folder`` retrains the model from the old
``config.yaml`` (through the legacy translation) and puts it beside the old files.
The fingerprints show the new trainer gives the old one's numbers bit for bit, so the
recorded evaluation still has to come out."""

from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path

import pytest

from creep_env.cli import main

FIXTURES = Path(__file__).resolve().parent / "fixtures"
LEGACY = FIXTURES / "legacy_run"


def _run_folder(name: str, run: Path) -> Path:
    """The old run folder ``name`` at ``run``, with a model trained from its config."""
    shutil.copytree(FIXTURES / name, run)
    trained = run.parent / f"{run.name}_trained"
    args = ["train", "--config", str(run / "config.yaml"), "--out", str(trained), "--quiet"]
    assert main(args) == 0
    shutil.copy(trained / "model.zip", run / "model.zip")
    return run


@pytest.mark.parametrize("name", ["legacy_run", "legacy_run_late"])
def test_legacy_run_evaluates(tmp_path: Path, name: str) -> None:
    run = _run_folder(name, tmp_path / "run")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. SB3's "Could not deserialize object"
        assert main(["evaluate", str(run), "--out", str(tmp_path / "ev")]) == 0
    got = json.loads((tmp_path / "ev" / "evaluate.json").read_text(encoding="utf-8"))
    want = json.loads((FIXTURES / name / "evaluation.json").read_text(encoding="utf-8"))
    assert [p["margin"] for p in got["points"]] == [p["margin"] for p in want["points"]]


def test_legacy_run_compares(tmp_path: Path) -> None:
    (tmp_path / "ppo").mkdir()
    _run_folder("legacy_run", tmp_path / "ppo" / "seed_0")
    shutil.rmtree(tmp_path / "ppo" / "seed_0_trained")
    assert main(["compare", str(tmp_path / "ppo"), "--out", str(tmp_path / "cmp")]) == 0
    assert any((tmp_path / "cmp").iterdir())


def test_legacy_config_loads_as_a_config_file() -> None:
    from agents.config import config_to_dict, load_config

    cfg = load_config(LEGACY / "config.yaml")  # every section recorded, unused ones too
    assert cfg.algo == "ppo" and cfg.ppo.sb3["net_arch"] == [8]
    assert "offpolicy" not in config_to_dict(cfg)
