"""Exact checkpoints of a training run (``agents.train``).

A checkpoint is three files in ``checkpoints/``: ``step_<N>.zip`` (the model),
``step_<N>.rng.pt`` (the generators, the environment's state, the next observation and
the extensions' states) and the manifest ``step_<N>.json`` (steps, wall time,
learning-curve rows so far, and the size and SHA-256 of the other parts). TD3 and SAC
add their replay buffer (``step_<N>.buffer.pkl``). Each part is written atomically, the
manifest last, so a kill at any moment leaves either a complete checkpoint or a torn
one without a valid manifest; ``latest_checkpoint`` takes the newest complete one and
says which torn ones it skipped.
"""

from __future__ import annotations

import hashlib
import io
import re
import sys
from pathlib import Path
from typing import Any

from agents.runs import RunError, atomic_write_bytes, atomic_write_json, read_manifest_checked

__all__ = ["BUFFER", "latest_checkpoint", "read_manifest", "save_checkpoint"]

_CKPT_RE = re.compile(r"^step_(\d{1,15})\.(zip|rng\.pt|buffer\.pkl|json)$")
_CKPT_PARTS = (".zip", ".rng.pt")
BUFFER = ".buffer.pkl"
"""The replay buffer of TD3 and SAC, a third part of their checkpoints."""


def _digest(data: bytes) -> dict[str, Any]:
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def save_checkpoint(
    ckdir: Path, steps: int, model: Any, aux: dict[str, Any], meta: dict[str, Any]
) -> Path:
    """Write checkpoint ``step_<steps>`` into ``ckdir``: the model and ``aux`` (saved with
    ``torch.save``) atomically, then the manifest (``meta`` plus ``env_steps`` and the
    parts' sizes and hashes), atomically and last. Returns the manifest's path."""
    import torch

    ckdir.mkdir(parents=True, exist_ok=True)
    stem = f"step_{steps}"
    parts: dict[str, bytes] = {}
    buf = io.BytesIO()
    model.save(buf)
    parts[stem + ".zip"] = buf.getvalue()
    buf = io.BytesIO()
    torch.save(aux, buf)
    parts[stem + ".rng.pt"] = buf.getvalue()
    if hasattr(model, "save_replay_buffer"):  # TD3, SAC
        buf = io.BytesIO()
        model.save_replay_buffer(buf)
        parts[stem + BUFFER] = buf.getvalue()
    for name, data in parts.items():
        atomic_write_bytes(ckdir / name, data)
    manifest = {**meta, "env_steps": steps, "files": {n: _digest(d) for n, d in parts.items()}}
    path = ckdir / f"{stem}.json"
    atomic_write_json(path, manifest)
    return path


def _manifest_problem(ckdir: Path, steps: int) -> tuple[dict[str, Any] | None, str]:
    """``(manifest, "")`` of a complete checkpoint, or ``(None, why not)``."""
    path = ckdir / f"step_{steps}.json"
    if not path.exists():
        return None, "no manifest"
    try:
        meta = read_manifest_checked(path)  # types and ranges: a hand-edited one is named
    except RunError as exc:
        return None, f"unreadable manifest: {str(exc).removeprefix(f'{path}: ')}"
    if meta["env_steps"] != steps:
        return None, "manifest of another step"
    files = meta.get("files")
    extra = (BUFFER,) if isinstance(files, dict) and f"step_{steps}{BUFFER}" in files else ()
    for suffix in (*_CKPT_PARTS, *extra):
        name = f"step_{steps}{suffix}"
        try:
            data = (ckdir / name).read_bytes()
        except OSError:
            return None, f"{name} missing"
        if isinstance(files, dict):  # written by save_checkpoint
            if files.get(name) != _digest(data):
                return None, f"{name} does not match its manifest"
        elif not data:  # an older manifest without sizes: the part must at least be there
            return None, f"{name} is empty"
    return meta, ""


def latest_checkpoint(run_dir: Path, *, warn: bool = True) -> Path | None:
    """The newest *complete* checkpoint (its ``.zip``), or None.

    Newer torn checkpoints (a part or the manifest missing, empty or not matching, as a
    kill during a save leaves them) are skipped, each with a one-line warning on stderr.
    """
    ckdir = run_dir / "checkpoints"
    steps = sorted(
        {int(m.group(1)) for p in ckdir.glob("step_*") if (m := _CKPT_RE.match(p.name))},
        reverse=True,
    )
    for s in steps:
        meta, why = _manifest_problem(ckdir, s)
        if meta is not None:
            return ckdir / f"step_{s}.zip"
        if warn:
            print(
                f"creep: warning: {ckdir}: skipping torn checkpoint step_{s} ({why})",
                file=sys.stderr,
            )
    return None


def read_manifest(ckpt: Path) -> dict[str, Any]:
    """The manifest of a checkpoint found by ``latest_checkpoint`` (its ``.zip`` path)."""
    return read_manifest_checked(ckpt.with_suffix(".json"))
