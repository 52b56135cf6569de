"""Restarts: independent starts of one run, of which the best is kept
(``restarts.candidates`` > 1, docs/agents.md), as a driver above ``agents.train``.

The driver owns the budget arithmetic: ``total_steps`` is the budget of all starts;
each candidate is an ordinary run of its own seed (``candidate_seeds``) in
``candidates/seed_<s>/``, trained by ``agents.train.learn`` until ``select_at`` (it
stops there by itself, at a rollout boundary, leaving a checkpoint), on schedules that
span the kept candidate's steps (``schedule: kept``) or the whole budget (``budget``).
The candidate whose curve row at the stop has the highest deterministic mean margin
is resumed until the budget is spent (``kept_steps``), so it is exactly its
uninterrupted run, and evaluated in the run folder with the other candidates' steps
and seconds counted first. Resumable at every stage: a stopped candidate is not
trained again, the selection (``selection.json``) is written once.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.checkpoints import latest_checkpoint, read_manifest
from agents.config import ExperimentConfig, RestartsConfig, config_to_dict
from agents.runs import (
    RunError,
    atomic_write_json,
    atomic_write_text,
    check_owner,
    curve_text,
    read_curve,
    read_selection,
    write_header,
)

__all__ = [
    "SELECTION",
    "candidate_config",
    "candidate_seeds",
    "kept_steps",
    "train_restarts",
]

SELECTION = "selection.json"
"""A restarts run's choice: each candidate's seed, steps and deterministic mean margin at
the selection step, and the kept one (written once every candidate has stopped)."""


def candidate_seeds(cfg: ExperimentConfig) -> list[int]:
    """The restart candidates' seeds: independent streams of numpy's ``SeedSequence(seed)``."""
    state = np.random.SeedSequence(cfg.seed).generate_state(cfg.restarts.candidates)
    return [int(x) for x in state]


def kept_steps(cfg: ExperimentConfig) -> int:
    """The env steps the kept candidate trains in all: the budget less the others'."""
    r = cfg.restarts
    return cfg.total_steps - (r.candidates - 1) * r.select_at


def candidate_config(cfg: ExperimentConfig, seed: int) -> ExperimentConfig:
    """One restart candidate: an ordinary run of ``seed`` whose schedules span the kept
    candidate's steps (``restarts.schedule: kept``) or the whole budget (``budget``)."""
    steps = kept_steps(cfg) if cfg.restarts.schedule == "kept" else cfg.total_steps
    return dataclasses.replace(cfg, seed=seed, total_steps=steps, restarts=RestartsConfig())


def _stopped_row(sub: Path) -> dict[str, Any] | None:
    """A stopped candidate's selection record from its checkpoint's manifest (the curve
    row ``learn`` returned there), or None if it has no checkpoint."""
    ckpt = latest_checkpoint(sub, warn=False) if sub.is_dir() else None
    if ckpt is None:
        return None
    meta = read_manifest(ckpt)
    steps, row = int(meta["env_steps"]), meta.get("last_row")
    if row is None:  # a manifest written before issue 22: the curve's row at the stop
        rows = [r for r in read_curve(sub / "progress.csv") if r["env_steps"] == str(steps)]
        if not rows:
            raise RunError(f"{sub}: progress.csv has no row at the selection step {steps}")
        row = rows[-1]
    return {
        "env_steps": steps,
        "wall_time": float(meta["wall_time"]),
        "margin_mean": float(row["margin_mean"]),
    }


def _select(
    cfg: ExperimentConfig, subs: dict[int, Path], argv: Sequence[str] | None, quiet: bool
) -> dict[str, Any]:
    """Train every candidate to ``select_at`` (those not stopped there yet) and keep the
    one with the highest mean margin there (ties: the first)."""
    from agents.learn import learn

    rows = []
    for k, (seed, sub) in enumerate(subs.items()):
        row = _stopped_row(sub)
        if row is None or row["env_steps"] < cfg.restarts.select_at:  # not started, or killed
            if not quiet:
                print(f"candidate {k + 1} of {len(subs)}: seed {seed}", file=sys.stderr)
            done = learn(
                candidate_config(cfg, seed),
                sub,
                argv=argv,
                resume=sub.exists(),
                quiet=quiet,
                stop_at=cfg.restarts.select_at,
            )
            assert done.last_row is not None  # a stop always logs its row
            row = {
                "env_steps": int(done.last_row["env_steps"]),
                "wall_time": done.wall_time,
                "margin_mean": float(done.last_row["margin_mean"]),
            }
        rows.append({"seed": seed, **row})
    best = max(range(len(rows)), key=lambda i: (rows[i]["margin_mean"], -i))
    return {"kept_seed": rows[best]["seed"], "candidates": rows}


def train_restarts(
    cfg: ExperimentConfig, run: Path, argv: Sequence[str] | None, resume: bool, quiet: bool
) -> dict[str, Any]:
    """Select, train the kept candidate on, and evaluate it in ``run`` (see the module);
    the caller holds ``run``'s lock. Returns the final evaluation."""
    from agents.learn import Learned, final_evaluation, learn, save_model

    check_owner(run, config_to_dict(cfg), restart=resume)
    subs = {s: run / "candidates" / f"seed_{s}" for s in candidate_seeds(cfg)}
    write_header(run, config_to_dict(cfg), argv, resumed=resume and (run / "candidates").exists())
    if (run / SELECTION).exists():
        selection = read_selection(run / SELECTION, candidate_seeds(cfg))
    else:
        selection = _select(cfg, subs, argv, quiet)
        atomic_write_json(run / SELECTION, selection)
    kept = int(selection["kept_seed"])
    kept_cfg = candidate_config(cfg, kept)
    done = learn(kept_cfg, subs[kept], argv=argv, resume=True, quiet=quiet, stop_at=kept_steps(cfg))
    save_model(done.model, run / "model.zip")  # the run's model, for creep evaluate
    others = [c for c in selection["candidates"] if c["seed"] != kept]
    steps_before = sum(int(c["env_steps"]) for c in others)
    wall_before = sum(float(c["wall_time"]) for c in others)
    _shift_curve(subs[kept] / "progress.csv", run / "progress.csv", steps_before, wall_before)
    first = done.first_success
    if first is not None:
        first = (first[0] + steps_before, first[1] + wall_before)
    total = Learned(done.model, done.wall_time + wall_before, first, done.last_row)
    return final_evaluation(cfg, run, total, int(done.model.num_timesteps) + steps_before)


def _shift_curve(src: Path, dst: Path, steps: int, wall: float) -> None:
    """The kept candidate's learning curve, counted after the other candidates' steps and
    seconds (as if they had run first)."""
    rows = read_curve(src)
    for r in rows:
        r["env_steps"] = str(int(r["env_steps"]) + steps)
        r["wall_time"] = str(round(float(r["wall_time"]) + wall, 3))
    atomic_write_text(dst, curve_text(rows))
