"""``creep sweep --backend ray``: a 2 x 2 sweep on a local Ray instance with 2 CPUs gives
the same per-run results as running the runs one by one, and resumes after a stop."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

pytest.importorskip("yaml")
pytest.importorskip("ray")

from agents.runs import is_finished
from agents.sweep import SerialExecutor, expand, load_sweep, run_one, run_sweep
from agents.sweep_ray import RayExecutor

pytestmark = [pytest.mark.ray, pytest.mark.slow]

CONFIG = """\
name: tiny_random
algo: random
total_steps: 256
env:
  beta: 0.85
baseline:
  batch_size: 64
log:
  eval_every: 128
  checkpoint_every: 0
  tensorboard: false
"""


def make_sweep(root: Path, out: str) -> Path:
    (root / "base.yaml").write_text(CONFIG)
    sweep = root / f"{out}.yaml"
    sweep.write_text(
        f"out: {root / out}\nseeds: 2\ngroups:\n"
        "  - config: base.yaml\n    grid: {env.beta: [0.8, 0.9]}\n"
    )
    return sweep


def evaluations(out: Path) -> dict[str, object]:
    return {
        str(p.parent.relative_to(out)): [pt["gait"] for pt in json.loads(p.read_text())["points"]]
        for p in sorted(out.rglob("evaluation.json"))
    }


def test_ray_sweep_matches_one_by_one_and_resumes(tmp_path: Path) -> None:
    serial = run_sweep(make_sweep(tmp_path, "serial"), SerialExecutor(), log=lambda _: None)
    assert [r.status for r in serial] == ["done"] * 4

    sweep = make_sweep(tmp_path, "ray")
    specs = expand(load_sweep(sweep))
    # a first, interrupted sweep: only two runs got done
    first = list(RayExecutor(max_parallel=2).map(run_one, specs[:2]))
    assert {r.status for r in first} == {"done"}
    half = Path(specs[2].run_dir)
    half.mkdir(parents=True)
    (half / "partial.txt").write_text("a run that died before its evaluation")
    assert not is_finished(half)

    results = run_sweep(sweep, RayExecutor(max_parallel=2), log=lambda _: None)
    statuses = sorted(r.status for r in results)
    assert statuses == ["done", "done", "skipped", "skipped"]  # nothing ran twice
    assert all(is_finished(s.run_dir) for s in specs)
    assert evaluations(tmp_path / "ray") == evaluations(tmp_path / "serial")
    assert (tmp_path / "ray" / "compare").is_dir()
    shutil.rmtree(tmp_path / "ray" / "compare")
