"""End-to-end tests of the agents through the ``creep`` CLI: tiny runs, a few seconds each.

Training needs torch and stable-baselines3 (``@pytest.mark.train``); the search
baselines and the oracle need only numpy, cma and PyYAML.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("yaml")

from train_configs import tiny_yaml

from creep_env.cli import main


def tiny_config(tmp_path: Path, tensorboard: bool = False, figure: bool = False) -> Path:
    p = tmp_path / "tiny.yaml"
    text = tiny_yaml(
        {"env.encoding": "ordered", "log.tensorboard": tensorboard, "eval.figure": figure}
    )
    p.write_text(text, encoding="utf-8")
    return p


def evaluation(run: Path) -> dict:  # type: ignore[type-arg]
    return json.loads((run / "evaluation.json").read_text(encoding="utf-8"))


def learned_gaits(run: Path) -> list[dict]:  # type: ignore[type-arg]
    return [p["gait"] for p in evaluation(run)["points"]]


@pytest.mark.train
@pytest.mark.slow
def test_train_evaluate_compare_through_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tiny_config(tmp_path, tensorboard=True, figure=True)
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    for name in ("config.yaml", "command.txt", "meta.json", "progress.csv", "model.zip",
                 "evaluation.json", "evaluation.md", "gait.png"):  # fmt: skip
        assert (run / name).is_file(), name
    assert list((run / "checkpoints").glob("step_*.zip"))
    assert list((run / "tb").rglob("events.out.tfevents.*"))
    assert "creep train --config" in (run / "command.txt").read_text()
    rows = (run / "progress.csv").read_text().splitlines()
    assert rows[0].startswith("env_steps,wall_time") and len(rows) >= 4
    ev = evaluation(run)
    assert ev["env_steps"] >= 512 and len(ev["points"]) == 1
    p = ev["points"][0]
    assert p["beta"] == 0.85 and p["optimum"] == pytest.approx(0.1)
    if p["margin"] is not None:
        assert p["gap_optimum"] == pytest.approx(0.1 - p["margin"])
    capsys.readouterr()

    assert main(["evaluate", str(run), "--beta", "0.8", "0.9", "--out", str(tmp_path / "ev")]) == 0
    out = capsys.readouterr().out
    assert "| 0.8000 |" in out and "| 0.9000 |" in out
    data = json.loads((tmp_path / "ev" / "evaluate.json").read_text())
    assert [q["beta"] for q in data["points"]] == [0.8, 0.9]
    assert (tmp_path / "ev" / "gait.png").stat().st_size > 1000

    cmp_dir = tmp_path / "cmp"
    assert main(["compare", str(run), "--out", str(cmp_dir)]) == 0
    md = (cmp_dir / "compare.md").read_text()
    assert "| tiny | ppo | ordered | 0.85 |" in md
    groups = json.loads((cmp_dir / "compare.json").read_text())["groups"]
    assert groups[0]["n_runs"] == 1
    assert (cmp_dir / "margin_vs_beta.png").is_file()
    assert (cmp_dir / "learning_curves.png").is_file()


@pytest.mark.train
@pytest.mark.slow  # ~5 s of training twice: with the slow tests (make test)
def test_same_seed_same_gait_and_resume_continues_exactly(tmp_path: Path) -> None:
    cfg = tiny_config(tmp_path)
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["train", "--config", str(cfg), "--seed", "3", "--out", str(a), "--quiet"]) == 0
    assert main(["train", "--config", str(cfg), "--seed", "3", "--out", str(b), "--quiet"]) == 0
    assert learned_gaits(a) == learned_gaits(b)

    # interrupted run: keep only the first checkpoint, drop the end, resume
    c = tmp_path / "c"
    assert main(["train", "--config", str(cfg), "--seed", "3", "--out", str(c), "--quiet"]) == 0
    for f in ("evaluation.json", "model.zip"):
        (c / f).unlink()
    for f in (c / "checkpoints").glob("step_512.*"):
        f.unlink()
    assert sorted(p.name for p in (c / "checkpoints").glob("*.zip")) == ["step_256.zip"]
    assert main(["train", "--resume", str(c), "--quiet"]) == 0
    assert learned_gaits(c) == learned_gaits(a)
    assert "# resumed" in (c / "command.txt").read_text()
    steps = [int(r.split(",")[0]) for r in (c / "progress.csv").read_text().splitlines()[1:]]
    assert steps == sorted(set(steps)), "a resumed curve has no repeated rows"


@pytest.mark.train
def test_train_refuses_to_overwrite_a_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tiny_config(tmp_path)
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["train", "--config", str(cfg), "--out", str(run), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds a finished run" in err


def test_config_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("ppo:\n  learning_rate: fast\n", encoding="utf-8")
    assert main(["baseline", "random", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ppo.learning_rate" in err and str(bad) in err
    assert "Traceback" not in err
    assert main(["baseline", "random", "--config", str(tmp_path / "missing.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err
    assert main(["compare", str(tmp_path), "--out", str(tmp_path / "c")]) == 2
    assert "no finished runs" in capsys.readouterr().err
    assert main(["train", "--resume", str(tmp_path)]) == 2
    assert "not a run folder" in capsys.readouterr().err


@pytest.mark.parametrize("algo", ["random", pytest.param("cma", marks=pytest.mark.slow)])
def test_search_baselines_on_a_tiny_budget(tmp_path: Path, algo: str) -> None:
    cfg = tiny_config(tmp_path)
    run = tmp_path / algo
    args = ["baseline", algo, "--config", str(cfg), "--out", str(run), "--quiet"]
    if algo == "random":  # CMA-ES sets its own population (baseline.cma_popsize)
        args += ["--set", "baseline.batch_size=100"]
    assert main([*args, "--set", "total_steps=600"]) == 0
    ev = evaluation(run)
    assert ev["algo"] == algo and ev["env_steps"] == 600
    best = json.loads((run / "best_action.json").read_text())
    assert len(best["action"]) == 11 and all(-1 <= a <= 1 for a in best["action"])
    # the reported gait is the best action found, and its margin is the best reward
    assert ev["points"][0]["reward"] == pytest.approx(best["reward"], abs=1e-12)
    rows = (run / "progress.csv").read_text().splitlines()[1:]
    curve = [float(r.split(",")[4]) for r in rows]
    assert curve == sorted(curve), "best-so-far never gets worse"


def test_oracle_baseline_equals_table_i(tmp_path: Path) -> None:
    from creep_env.paper import table_i_margin

    cfg = tiny_config(tmp_path)
    run = tmp_path / "oracle"
    betas = ["--set", "eval.betas=[0.8, 0.85, 0.9, 0.95]"]
    assert main(["baseline", "oracle", "--config", str(cfg), "--out", str(run), *betas]) == 0
    ev = evaluation(run)
    assert ev["success"] and ev["env_steps"] == 0
    for p in ev["points"]:
        assert p["sequence"] == "1423" and p["gait_name"] == "crawl"
        assert p["margin"] == pytest.approx(table_i_margin("1423", p["beta"]), abs=1e-9)
        assert p["gap_table_i"] == pytest.approx(0.0, abs=1e-9)


def test_compare_groups_seeds_and_splits_variants(tmp_path: Path) -> None:
    cfg = tiny_config(tmp_path)
    base = ["baseline", "random", "--config", str(cfg), "--quiet", "--set", "total_steps=300"]
    for bsz in (50, 100):
        for seed in (0, 1):
            out = tmp_path / f"b{bsz}" / f"s{seed}"
            extra = ["--set", f"baseline.batch_size={bsz}", "--seed", str(seed)]
            assert main([*base, *extra, "--out", str(out)]) == 0
    cmp_dir = tmp_path / "cmp"
    assert main(["compare", str(tmp_path / "b50"), str(tmp_path / "b100"), "--out",
                 str(cmp_dir), "--no-figures"]) == 0  # fmt: skip
    groups = json.loads((cmp_dir / "compare.json").read_text())["groups"]
    assert sorted(g["variant"] for g in groups) == ["batch_size=100", "batch_size=50"]
    assert all(g["n_runs"] == 2 and g["seeds"] == [0, 1] for g in groups)
    for g in groups:
        runs = [evaluation(Path(d)) for d in g["run_dirs"]]
        assert g["n_success"] == sum(r["success"] for r in runs)
        assert g["ratio_min"] == min(r["ratio_min"] for r in runs)
    rows = (cmp_dir / "runs.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 and rows[0].startswith("name,variant,algo")
    assert not (cmp_dir / "margin_vs_beta.png").exists()
