"""Normalised scores of the registered tasks, in the manner of D4RL's and Atari's.

``score(env_id, episode_return, beta=None)`` maps an episode's return to

    score = (return - random(beta)) / (optimum(beta) - random(beta))

so that **0 is the mean return of a uniform random policy** (actions drawn uniformly
from the action box) and **1 is the optimum**: the return of the oracle's best gait
(``creep_env.oracle``; Table I's ``beta - 3/4`` for the quadruped). A score can exceed
1 only by rounding (the optimum is exact) and goes below 0 for a policy worse than
random.

Where beta is fixed (every id but ``CreepingGaitContext-v0``) both constants are
numbers. Where beta is drawn per episode, each episode is normalised **at its own
beta**: ``optimum(beta)`` is the exact optimum at that beta (``beta - 3/4``) and
``random(beta)`` is the random policy's mean return at that beta, measured on a grid
of duty factors and interpolated linearly between grid points (pass
``beta=info["beta"]``, or the observation). The mean of the per-episode scores is
the task's score.

The constants live in ``creep_env/scores.json`` (package data) and in the table of
``docs/benchmark.md``; both are written by one command::

    python -m creep_env.scores --write          # recompute, write the JSON and the table

It estimates each random mean from ``2**20`` uniform actions (``2**18`` per grid beta
for the contextual task; 512 for the MuJoCo task, whose episodes take ~0.1 s;
``2**14`` whole episodes of uniform actions for the walking task) with a fixed seed,
through the native vector environment where the id has one, and records the standard
error. The walking task ``CreepingGaitWalk-v0`` has episodes of many steps: its score
applies to the episode's return (the sum of its rewards), and its optimum is
``walk_optimum`` (the best steady-state margin of a periodic gait, ``docs/walk.md``).
This module imports neither Gymnasium nor numpy until a score is recomputed.
"""

from __future__ import annotations

import argparse
import bisect
import functools
import json
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from creep_env import markdown

__all__ = ["ScoreRef", "score", "score_refs"]

SCORES_JSON = Path(__file__).with_name("scores.json")
DOC_TABLE = Path(__file__).resolve().parents[1] / "docs" / "benchmark.md"
TABLE_BEGIN = "<!-- scores table: python -m creep_env.scores --write -->"
TABLE_END = "<!-- end of scores table -->"
SEED = 20261216
N_SAMPLES = 2**20
N_SAMPLES_GRID = 2**18
N_SAMPLES_MUJOCO = 512
N_SAMPLES_WALK = 2**14
CONTEXT_GRID = tuple(round(0.76 + 0.01 * k, 2) for k in range(23))
"""Duty factors at which the contextual task's random mean is measured: 0.76 ... 0.98."""


@dataclass(frozen=True)
class ScoreRef:
    """Reference returns of one registered id (see the module docstring).

    Attributes:
        env_id: the id, without the module prefix (``creep_env/CreepingGait-v0``).
        betas: the duty factors of the references (one for a fixed-beta task).
        optimum: the optimum's return at each of ``betas``.
        random: the random policy's mean return at each of ``betas``.
        random_stderr: standard error of each random mean.
        n_samples: uniform actions per random mean.
        contextual: beta is drawn per episode: normalise at the episode's beta.
        optimum_form: how the optimum is known (``"beta - 3/4"``, ``"oracle"``, ...).
    """

    env_id: str
    betas: tuple[float, ...]
    optimum: tuple[float, ...]
    random: tuple[float, ...]
    random_stderr: tuple[float, ...]
    n_samples: int
    contextual: bool
    optimum_form: str

    def at(self, beta: float | None) -> tuple[float, float]:
        """``(random, optimum)`` at ``beta`` (linear interpolation on the grid)."""
        if not self.contextual:
            if beta is not None and not math.isclose(beta, self.betas[0], abs_tol=1e-6):
                raise ValueError(
                    f"{self.env_id} has beta = {self.betas[0]}; its scores do not apply "
                    f"at beta = {beta}"
                )
            return self.random[0], self.optimum[0]
        if beta is None:
            raise ValueError(
                f"{self.env_id} draws beta per episode: pass the episode's beta "
                "(score(env_id, ret, beta=info['beta']))"
            )
        b = float(beta)
        lo, hi = self.betas[0], self.betas[-1]
        if not lo - 1e-6 <= b <= hi + 1e-6:
            raise ValueError(f"beta = {b} is outside {self.env_id}'s range [{lo}, {hi}]")
        b = min(max(b, lo), hi)
        k = min(max(bisect.bisect_right(self.betas, b) - 1, 0), len(self.betas) - 2)
        t = (b - self.betas[k]) / (self.betas[k + 1] - self.betas[k])
        rnd = self.random[k] + t * (self.random[k + 1] - self.random[k])
        opt = self.optimum[k] + t * (self.optimum[k + 1] - self.optimum[k])
        return rnd, opt


def _bare_id(env_id: str) -> str:
    """``"creep_env:creep_env/X-v0"`` -> ``"creep_env/X-v0"``."""
    if not isinstance(env_id, str):
        raise ValueError(f"env_id must be a string, got {env_id!r}")
    return env_id.split(":", 1)[1] if ":" in env_id else env_id


def _load(path: Path) -> dict[str, ScoreRef]:
    data = json.loads(path.read_text(encoding="utf-8"))
    out: dict[str, ScoreRef] = {}
    for env_id, d in data["ids"].items():
        out[env_id] = ScoreRef(
            env_id=env_id,
            betas=tuple(d["betas"]),
            optimum=tuple(d["optimum"]),
            random=tuple(d["random"]),
            random_stderr=tuple(d["random_stderr"]),
            n_samples=int(d["n_samples"]),
            contextual=bool(d["contextual"]),
            optimum_form=str(d["optimum_form"]),
        )
    return out


@functools.cache
def score_refs() -> dict[str, ScoreRef]:
    """The reference returns of every scored id, from ``creep_env/scores.json``."""
    return _load(SCORES_JSON)


def score(env_id: str, episode_return: float, beta: float | None = None) -> float:
    """Normalised score of one episode: 0 = uniform random policy's mean, 1 = optimum.

    Args:
        env_id: a registered id, with or without the module prefix
            (``"creep_env:creep_env/CreepingGait-v0"`` or ``"creep_env/CreepingGait-v0"``).
        episode_return: the episode's return (one step: its reward).
        beta: the episode's duty factor; needed for ``CreepingGaitContext-v0`` (pass
            ``info["beta"]``), optional (and checked) for the fixed-beta ids.

    Raises:
        ValueError: unknown id, missing beta for the contextual id, a beta outside
            the id's range, or a non-finite return.
    """
    refs = score_refs()
    key = _bare_id(env_id)
    ref = refs.get(key)
    if ref is None:
        raise ValueError(f"no score constants for {env_id!r}; scored ids: {', '.join(refs)}")
    ret = float(episode_return)
    if not math.isfinite(ret):
        raise ValueError(f"episode_return = {ret} must be finite")
    rnd, opt = ref.at(beta)
    return (ret - rnd) / (opt - rnd)


# ------------------------------------------------------------------ regeneration
def _optimum_action(env: Any, beta: float) -> Any:
    """The oracle's best creeping gait at ``beta`` as an action of ``env``'s encoding."""
    from creep_env.envs.creeping_gait import GaitTask
    from creep_env.oracle import best_creeping_gait

    task: GaitTask = env.unwrapped.task
    res = best_creeping_gait(task.n_legs, beta, task.geometry)
    if res.gait is None:
        raise RuntimeError(f"the oracle found no optimum at beta = {beta}: {res.status}")
    return task.encoding.encode(res.gait)


def _optimum_return(env_id: str, beta: float, contextual: bool) -> tuple[float, str]:
    """The return of the oracle's gait (and how the optimum is known)."""
    import gymnasium as gym

    env = gym.make(env_id)
    if "Walk" in env_id:  # multi-step: the best steady-state margin of a periodic gait
        from creep_env.envs.walk import walk_optimum

        best = walk_optimum(beta, getattr(env.unwrapped, "task").geometry)  # noqa: B009
        env.close()
        if best is None:
            raise RuntimeError(f"{env_id}: walk_optimum knows no optimum at beta = {beta}")
        return best[0], "walk_optimum (Eq. 38 crawl, longest strokes)"
    try:
        env.reset(seed=0, options={"beta": beta} if contextual else None)
        _, reward, *_ = env.step(_optimum_action(env, beta))
        task: Any = getattr(env.unwrapped, "task")  # noqa: B009  (not on gym.Env)
        exact = task.optimum(beta)
        form = "beta - 3/4" if task.closed_form else "oracle (LP)"
        if "Mujoco" in env_id:
            return float(reward), "oracle's gait walked in MuJoCo"
        if exact is None or abs(float(reward) - exact) > 1e-6 * max(1.0, abs(exact)):
            raise RuntimeError(f"{env_id}: the oracle's gait returns {reward}, optimum {exact}")
        return float(exact), form
    finally:
        env.close()


def _random_mean(
    env_id: str, beta: float | None, n: int, seed: int, vector: bool
) -> tuple[float, float]:
    """Mean and standard error of the return of ``n`` uniform actions."""
    import gymnasium as gym
    import numpy as np

    rng = np.random.default_rng(seed)
    options = None if beta is None else {"beta": beta}
    rewards: list[Any] = []
    if "Walk" in env_id:  # multi-step episodes: the return is the episode's sum
        env = gym.make(env_id)
        box0: Any = env.action_space
        env.reset(seed=seed)
        for _ in range(n):
            total, done = 0.0, False
            while not done:
                act = rng.uniform(box0.low, box0.high).astype(np.float32)
                _, r, term, trunc, _ = env.step(act)
                total += float(r)
                done = bool(term or trunc)
            rewards.append(np.array([total]))
            env.reset()
        env.close()
    elif vector:
        batch = 1024
        venv = gym.make_vec(env_id, num_envs=batch, vectorization_mode="vector_entry_point")
        venv.reset(seed=seed, options=options)
        space: Any = venv.single_action_space
        low, high = space.low, space.high
        for _ in range(n // batch):
            acts = rng.uniform(low, high, size=(batch, low.shape[0])).astype(np.float32)
            if options is not None:
                venv.reset(options=options)
            _, r, *_ = venv.step(acts)
            rewards.append(np.asarray(r, dtype=np.float64))
        venv.close()
    else:
        env = gym.make(env_id)
        env.reset(seed=seed)
        box: Any = env.action_space
        low, high = box.low, box.high
        for _ in range(n):
            env.reset(options=options)
            _, r, *_ = env.step(rng.uniform(low, high).astype(np.float32))
            rewards.append(np.array([float(r)]))
        env.close()
    all_r = np.concatenate(rewards)
    return float(all_r.mean()), float(all_r.std(ddof=1) / math.sqrt(len(all_r)))


def compute_refs(
    ids: Sequence[str] | None = None,
    *,
    n_samples: int = N_SAMPLES,
    n_samples_grid: int = N_SAMPLES_GRID,
    n_samples_mujoco: int = N_SAMPLES_MUJOCO,
    n_samples_walk: int = N_SAMPLES_WALK,
    seed: int = SEED,
    progress: bool = False,
) -> dict[str, ScoreRef]:
    """Measure the references of ``ids`` (default: every scored id)."""
    import gymnasium as gym

    import creep_env.envs as envs

    envs.register_envs()
    out: dict[str, ScoreRef] = {}
    for env_id in ids if ids is not None else envs.SCORED_IDS:
        t0 = time.perf_counter()
        spec = gym.spec(env_id)
        kwargs = dict(spec.kwargs)
        contextual = kwargs.get("beta_range") is not None
        vector = spec.vector_entry_point is not None
        n = n_samples_grid if contextual else n_samples
        if "Mujoco" in env_id:
            n = n_samples_mujoco
        if "Walk" in env_id:
            n = n_samples_walk
        betas = CONTEXT_GRID if contextual else (float(kwargs.get("beta", 0.9)),)
        opt, rnd, err, forms = [], [], [], set()
        for b in betas:
            o, form = _optimum_return(env_id, b, contextual)
            m, s = _random_mean(env_id, b if contextual else None, n, seed, vector)
            opt.append(o)
            rnd.append(m)
            err.append(s)
            forms.add(form)
        out[env_id] = ScoreRef(
            env_id=env_id,
            betas=tuple(betas),
            optimum=tuple(opt),
            random=tuple(rnd),
            random_stderr=tuple(err),
            n_samples=n,
            contextual=contextual,
            optimum_form="; ".join(sorted(forms)),
        )
        if progress:
            print(f"{env_id}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return out


def _dump(refs: dict[str, ScoreRef]) -> str:
    ids = {
        k: {
            "betas": list(r.betas),
            "optimum": [round(x, 12) for x in r.optimum],
            "random": [round(x, 6) for x in r.random],
            "random_stderr": [round(x, 6) for x in r.random_stderr],
            "n_samples": r.n_samples,
            "contextual": r.contextual,
            "optimum_form": r.optimum_form,
        }
        for k, r in refs.items()
    }
    doc = {
        "generated_by": "python -m creep_env.scores --write",
        "seed": SEED,
        "definition": "score = (return - random(beta)) / (optimum(beta) - random(beta))",
        "ids": ids,
    }
    return json.dumps(doc, indent=1) + "\n"


def markdown_table(refs: dict[str, ScoreRef]) -> str:
    """The table of ``docs/benchmark.md`` (between its markers)."""
    header = ["id", "beta", "optimum (score 1)", "random mean (score 0)", "std. error", "samples"]
    rows = []
    for r in refs.values():
        if r.contextual:
            beta = f"U[{r.betas[0]}, {r.betas[-1]}]"
            opt = f"beta - 3/4 ({r.optimum[0]:.4f} ... {r.optimum[-1]:.4f})"
            rnd = f"{r.random[0]:.4f} ... {r.random[-1]:.4f} (interpolated on {len(r.betas)} betas)"
            err = f"<= {max(r.random_stderr):.1e}"
        else:
            beta, opt = f"{r.betas[0]}", f"{r.optimum[0]:.4f} ({r.optimum_form})"
            rnd, err = f"{r.random[0]:.4f}", f"{r.random_stderr[0]:.1e}"
        rows.append([f"`{r.env_id}`", beta, opt, rnd, err, f"{r.n_samples:,}"])
    return markdown.markdown_table(header, rows)


def write_table(refs: dict[str, ScoreRef], doc: Path = DOC_TABLE) -> None:
    """Replace the table between the markers of ``doc``."""
    text = doc.read_text(encoding="utf-8")
    head, sep, rest = text.partition(TABLE_BEGIN)
    _, sep2, tail = rest.partition(TABLE_END)
    if not sep or not sep2:
        raise RuntimeError(f"{doc} lacks the markers {TABLE_BEGIN!r} ... {TABLE_END!r}")
    doc.write_text(
        f"{head}{TABLE_BEGIN}\n{markdown_table(refs)}{TABLE_END}{tail}", encoding="utf-8"
    )


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m creep_env.scores [--write] [--id ID ...]``."""
    p = argparse.ArgumentParser(
        prog="python -m creep_env.scores",
        description="Recompute the score constants (random mean, optimum) of the ids.",
    )
    p.add_argument("--write", action="store_true", help="write scores.json and the docs table")
    p.add_argument("--id", nargs="+", dest="ids", help="only these ids (default: all)")
    args = p.parse_args(argv)
    refs = compute_refs(args.ids, progress=True)
    if args.write:
        merged = {**(score_refs() if SCORES_JSON.exists() and args.ids else {}), **refs}
        SCORES_JSON.write_text(_dump(merged), encoding="utf-8")
        write_table(merged)
        print(f"wrote {SCORES_JSON} and the table of {DOC_TABLE}")
    else:
        print(markdown_table(refs), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
