"""Native vector form of the body-conditioned ids (``creep_env.envs.body``): N episodes,
each with its own beta and body, evaluated as one batch (SAME_STEP autoreset: every
step ends every episode and draws the next N).

The single environment builds one ``GaitTask`` per episode; here the bodies differ
row by row, so the step decodes the timing with the ordered encoding (which does not
depend on the body), reads each row's placements in its own body's workspaces (the
encoding's formula, ``lo + beta + (span - beta) (a + 1)/2``, per row) and evaluates
all rows with ``creep_env.batch.batch_min_longitudinal_margin`` and, where a body's
same-side workspaces overlap, ``regular_min_clearance`` (Eq. 50-51; interfering gaits
get ``-inf``). A test keeps it equal to the single environment row by row (to 1e-9:
the batch kernel and the single env's agree to rounding).

Ordered encoding with the longitudinal reward only (what training uses).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from creep_env.arrays import FloatArray
from creep_env.batch import batch_min_longitudinal_margin
from creep_env.envs.body import BODY_SPLITS, DISTRIBUTIONS, Body, Split
from creep_env.envs.creeping_gait import GaitTask
from creep_env.envs.encodings import OrderedEncoding, sequence_legs_batch
from creep_env.gait import EVENT_TOL
from creep_env.geometry import regular_min_clearance

__all__ = ["CreepingGaitBodyVectorEnv"]

VECTOR_SETTINGS = ("key_actions", "margin_floor")


class CreepingGaitBodyVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """``num_envs`` body-conditioned episodes per step (see the module).

    Args:
        num_envs: N >= 1.
        n_legs: 4 or 6 (the distribution of ``creep_env.envs.body``).
        split: "train", "heldout" or "all", as the single environment.
        **settings: ``key_actions`` and ``margin_floor`` of ``CreepingGaitEnv``.
    """

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}  # noqa: RUF012

    def __init__(
        self, num_envs: int = 1, *, n_legs: int = 4, split: str = "train", **settings: Any
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        if n_legs not in DISTRIBUTIONS:
            raise ValueError(f"n_legs = {n_legs!r}; the body-conditioned ids have 4 or 6 legs")
        if split not in BODY_SPLITS:
            raise ValueError(f"split = {split!r}; choose one of {', '.join(BODY_SPLITS)}")
        unknown = sorted(set(settings) - set(VECTOR_SETTINGS))
        if unknown:
            raise ValueError(
                f"the vector CreepingGaitBody-v0 has no setting {', '.join(map(repr, unknown))}; "
                f"known: n_legs, split, {', '.join(VECTOR_SETTINGS)}"
            )
        self.distribution = DISTRIBUTIONS[n_legs]
        self.n_legs = n_legs
        self.split: Split = split
        self.num_envs = num_envs
        self.render_mode = None
        reference = GaitTask(
            n_legs=n_legs, beta=self.distribution.beta.hi, full_info=False, **settings
        )
        self.task = reference
        """A task on the default body: its encoding decodes the timing (body-free)."""
        assert isinstance(reference.encoding, OrderedEncoding)
        self.encoding: OrderedEncoding = reference.encoding
        self.margin_floor = reference.margin_floor
        self.single_action_space = self.encoding.action_space
        self.single_observation_space = spaces.Box(0.0, 1.0, (4,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._beta: FloatArray | None = None
        self._bodies: list[Body] = []
        self._rows: tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_]] | None = None

    # ------------------------------------------------------------ episodes
    def _draw(self) -> None:
        rng, dist = self.np_random, self.distribution
        pairs = [
            (dist.beta.sample(rng), dist.sample_body(rng, self.split)) for _ in range(self.num_envs)
        ]
        self._set(np.array([b for b, _ in pairs]), [body for _, body in pairs])

    def _set(self, beta: FloatArray, bodies: list[Body]) -> None:
        """Store the N contexts and each row's workspaces (as ``Encoding`` computes them)."""
        n = self.n_legs
        lo = np.empty((len(bodies), n))
        span = np.empty((len(bodies), n))
        delta = np.empty((len(bodies), n))
        for k, body in enumerate(bodies):
            geo = body.geometry(n)
            for leg in range(n):
                w_lo, w_hi = geo.workspace(leg + 1)
                lo[k, leg], span[k, leg] = w_lo, w_hi - w_lo
            delta[k] = geo.delta()
        overlap = np.array([geo_overlaps(body, n) for body in bodies])
        self._beta, self._bodies = beta, bodies
        self._rows = (lo, span, delta, overlap)

    def _obs(self) -> NDArray[np.float32]:
        assert self._beta is not None
        dist = self.distribution
        return np.stack(
            [
                dist.observation(float(b), body)
                for b, body in zip(self._beta, self._bodies, strict=True)
            ]
        )

    def _info(self) -> dict[str, Any]:
        assert self._beta is not None
        return {
            "beta": self._beta.copy(),
            "hip_spacing": np.array([b.hip_spacing for b in self._bodies]),
            "reach": np.array([b.reach for b in self._bodies]),
            "half_width": np.array([b.half_width for b in self._bodies]),
            "heldout": np.array([self.distribution.is_heldout(b) for b in self._bodies]),
        }

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start N episodes; ``options={"beta": (N,), "bodies": [Body, ...]}`` sets them
        (each checked as the single environment checks one)."""
        if isinstance(seed, list):
            seed = seed[0] if seed else None
        super().reset(seed=seed)
        if options and "bodies" in options:
            bodies = [b if isinstance(b, Body) else Body.from_dict(b) for b in options["bodies"]]
            beta = np.broadcast_to(np.asarray(options["beta"], dtype=np.float64), (len(bodies),))
            if len(bodies) != self.num_envs:
                raise ValueError(
                    f"options['bodies'] has {len(bodies)} bodies, num_envs is {self.num_envs}"
                )
            for b, body in zip(beta, bodies, strict=True):  # validation only
                GaitTask(n_legs=self.n_legs, beta=float(b), geometry=body.geometry(self.n_legs))
            self._set(beta.copy(), bodies)
        else:
            self._draw()
        return self._obs(), self._info()

    # ---------------------------------------------------------------- step
    def evaluate(self, actions: Any) -> tuple[FloatArray, dict[str, Any]]:
        """Rewards and ``final_info`` of ``actions`` (N, dim) for the current episodes."""
        if self._beta is None or self._rows is None:
            raise RuntimeError("call reset() before step()")
        act = np.asarray(actions)
        if act.shape != (self.num_envs, self.encoding.dim):
            raise ValueError(
                f"actions must have shape {(self.num_envs, self.encoding.dim)}, got {act.shape}"
            )
        clean = self.encoding.clean_batch(act)
        b, _, _, p = self.encoding.decode_batch(act, self._beta)
        lo, span, delta, overlap = self._rows
        n = self.n_legs
        beta = self._beta[:, None]
        g = lo + beta + (span - beta) * ((clean[:, 2 * n - 1 :] + 1.0) * 0.5)
        margin = batch_min_longitudinal_margin(b, g, delta, p, validate=False)
        bad = overlap & (regular_min_clearance(b, g, p) < -EVENT_TOL)
        margin = np.where(bad, -np.inf, margin)
        reward = np.maximum(margin, self.margin_floor)
        final = {
            **self._info(),
            "margin_longitudinal": margin,
            "interference": bad,
            "floored": ~(margin >= self.margin_floor),
            "sequence_legs": sequence_legs_batch(p),
            "gamma": g,
            "phi": p,
        }
        return reward, final

    def step(
        self, actions: NDArray[np.float32]
    ) -> tuple[
        NDArray[np.float32], FloatArray, NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]
    ]:
        """Evaluate N gaits, end the N episodes and start the next N (SAME_STEP)."""
        reward, final = self.evaluate(actions)
        old_obs = self._obs()
        self._draw()
        n = self.num_envs
        ones = np.ones(n, dtype=np.bool_)
        info: dict[str, Any] = {
            **self._info(),
            "final_obs": old_obs,
            "_final_obs": ones,
            "final_info": final,
            "_final_info": ones,
        }
        return self._obs(), reward, ones.copy(), np.zeros(n, dtype=np.bool_), info


def geo_overlaps(body: Body, n_legs: int) -> bool:
    """Whether the body's same-side workspaces overlap (then gaits are checked, Eq. 50-51)."""
    return body.geometry(n_legs).same_side_overlap() is not None
