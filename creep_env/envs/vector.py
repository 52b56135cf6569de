"""Native vector form of ``creep_env/CreepingGait-v0``: N gait designs per step, no loop
over environments.

Ordered encoding: ``creep_env.engine.ordered_rows``, the single environment's compiled
decoder and kernel run row by row in one call, so margins, gaits and sequences are the
single environment's bit for bit. Raw encoding: ``Encoding.decode_batch`` (bit-identical
to the single decoder) + ``creep_env.batch.batch_min_longitudinal_margin`` (the same
engine; its critical-instant route agrees with the single env to 1e-12).

``gym.make_vec("creep_env/CreepingGait-v0", num_envs=N,
vectorization_mode="vector_entry_point", **env_kwargs)`` builds it; it takes the single
environment's keywords (``full_info`` has another meaning here, see below).

Autoreset, ``autoreset_mode=`` (``metadata["autoreset_mode"]``), as Gymnasium's own vector
envs:

* ``AutoresetMode.SAME_STEP`` (default): every step ends every sub-environment's episode
  (``terminated`` all True, ``truncated`` all False) and starts the next one at once, so
  the observation returned by ``step`` is the *next* episode's context; the finished
  episode's observation is ``info["final_obs"]`` (``(N, 1)`` float32) and its results
  are in ``info["final_info"]``. Every step is a finished episode.
* ``AutoresetMode.NEXT_STEP``: a step that evaluates gaits returns the finished
  episodes' observations, ``terminated`` all True and the episodes' results as the info
  itself (the keys of ``final_info`` below); the *next* step ignores its actions and
  resets every sub-environment (reward 0, ``terminated`` all False, info ``{"beta"}``),
  so half of all steps are resets. This is the mode Gymnasium's vector wrappers that
  keep statistics of observations (``NormalizeObservation``, ``TransformObservation``,
  ...) require.

``reset`` is needed once, before the first step.

Info of ``step`` (dict of arrays, cheap):

* ``beta`` ``(N,)``: the new episodes' duty factors (``reset`` returns the same key);
* ``final_obs`` ``(N, 1)`` and ``final_info`` with ``beta``, ``margin_longitudinal``
  (strides, ``-inf`` where the pattern does not straddle the axis), ``margin_static``
  (only for ``reward="static"``), ``floored`` (bool), ``sequence_legs`` ``(N, n)`` int
  (touchdown order), ``optimum`` and ``regret`` (``nan`` where unknown: Table I's closed
  form where an Eq. 38 crawl fits the geometry, the oracle only with ``full_info``); each key comes
  with its ``_key`` mask (all True), as Gymnasium's vector infos do;
* with ``full_info=True`` also ``final_info["infos"]``: the list of the single
  environment's per-episode info dicts (slow: one Python evaluation per env).

Copies: every array returned by ``reset`` and ``step`` (observations, rewards, flags,
info arrays) is new, never a view of the work buffers or of the internal contexts, so
callers may keep and modify them.

Randomness: one generator (``self.np_random``, seeded by ``reset(seed=...)``) draws all
N contexts at once, so the contexts are not those of N single environments seeded
``seed + i``; the rewards of the same ``(beta, action)`` pairs are the same as the single
environment's (bit for bit on the default path, else to 1e-12). ``get_state()`` /
``set_state()`` hold the pending contexts and the generator, so a checkpoint restores
the env exactly without touching private attributes; the env pickles at any point.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from creep_env.arrays import FloatArray
from creep_env.batch import batch_min_longitudinal_margin
from creep_env.continuation import continue_margins
from creep_env.engine import ordered_rows
from creep_env.envs.checks import autoreset_arg, numeric_actions
from creep_env.envs.creeping_gait import GaitTask
from creep_env.envs.encodings import OrderedEncoding, sequence_legs_batch
from creep_env.gait import EVENT_TOL, GaitFormula
from creep_env.geometry import regular_min_clearance
from creep_env.margins import min_static_margin
from creep_env.spec import TaskSpec

__all__ = ["CreepingGaitVectorEnv"]


class CreepingGaitVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """``num_envs`` copies of ``CreepingGaitEnv`` evaluated as one batch (see the module).

    Args:
        num_envs: number of sub-environments N >= 1.
        full_info: add the per-env info dicts of the single environment (slow); their
            ``margin_static`` is computed too (``static_info`` follows ``full_info``).
        autoreset_mode: ``AutoresetMode.SAME_STEP`` (default) or ``NEXT_STEP`` (or their
            values ``"SameStep"``, ``"NextStep"``); see the module.
        **settings: the other settings of ``CreepingGaitEnv`` (``creep_env.spec.TaskSpec``;
            no ``static_info``, no ``render_mode``).
    """

    metadata: dict[str, Any] = {  # noqa: RUF012
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": [],
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        full_info: bool = False,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
        render_mode: str | None = None,
        **settings: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        self.autoreset_mode = autoreset_arg(
            autoreset_mode, "every episode lasts one step, so DISABLED has no use"
        )
        self.metadata = {**type(self).metadata, "autoreset_mode": self.autoreset_mode}
        self._pending_reset = False
        """NEXT_STEP: the last step ended the episodes; the next step resets them."""
        if render_mode is not None:
            raise ValueError("the vector environment does not render; use the single env")
        who = "the vector CreepingGait-v0"
        spec = TaskSpec.from_kwargs(settings, exclude=("full_info", "static_info"), who=who)
        spec = spec.replace(full_info=full_info, static_info=full_info)
        self.task = GaitTask(spec)
        self.full_info = full_info
        self.num_envs = num_envs
        self.render_mode = None
        self.encoding = self.task.encoding
        self.single_action_space = self.encoding.action_space
        self.single_observation_space = self.task.observation_space()
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._beta: FloatArray | None = None
        self._beta_scalar: float | None = None
        """The common duty factor of the current episodes when all share one (fast path)."""
        self._ordered = isinstance(self.encoding, OrderedEncoding)
        self._geo = self.task.decoder_rows
        self._fixed_optimum: tuple[float, float] | None = None

    def _contexts(self, options: dict[str, Any] | None) -> FloatArray:
        """The next N duty factors; sets ``_beta_scalar`` when they are all one value."""
        self._beta_scalar = None
        if options and "beta" in options:
            raw = np.broadcast_to(np.asarray(options["beta"], dtype=np.float64), (self.num_envs,))
            out = np.array([self.task.check_beta(float(b)) for b in raw])
            if out.min() == out.max():
                self._beta_scalar = float(out[0])
            return out
        if self.task.beta_range is None:
            self._beta_scalar = self.task.beta
        return self.task.sample_betas(self.np_random, self.num_envs)

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start N episodes; ``options={"beta": b}`` (scalar or ``(N,)``) sets the contexts."""
        if isinstance(seed, list):
            seed = seed[0] if seed else None
        super().reset(seed=seed)
        self._beta = self._contexts(options)
        self._pending_reset = False
        return self._beta.astype(np.float32)[:, None], self._reset_info()

    def _reset_info(self) -> dict[str, Any]:
        assert self._beta is not None
        info: dict[str, Any] = {"beta": self._beta.copy()}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            info["_beta"] = np.ones(self.num_envs, dtype=np.bool_)
        return info

    def step(
        self, actions: NDArray[np.float32]
    ) -> tuple[
        NDArray[np.float32],
        NDArray[np.float64],
        NDArray[np.bool_],
        NDArray[np.bool_],
        dict[str, Any],
    ]:
        """Evaluate N gaits and end the N episodes; SAME_STEP: start the next N at once;
        NEXT_STEP: the following call starts them (and ignores its actions)."""
        beta = self._beta
        if beta is None:
            raise RuntimeError("call reset() before step()")
        n = self.num_envs
        if self._pending_reset:  # NEXT_STEP: this step only resets
            self._pending_reset = False
            self._beta = self._contexts(None)
            return (
                self._beta.astype(np.float32)[:, None],
                np.zeros(n),
                np.zeros(n, dtype=np.bool_),
                np.zeros(n, dtype=np.bool_),
                self._reset_info(),
            )
        reward, final = self._finish(actions, beta)
        old_obs = beta.astype(np.float32)[:, None]
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._pending_reset = True
            terminated = np.ones(n, dtype=np.bool_)
            return old_obs, reward, terminated, np.zeros(n, dtype=np.bool_), final
        self._beta = self._contexts(None)
        info: dict[str, Any] = {
            "beta": self._beta.copy(),
            "final_obs": old_obs,
            "_final_obs": np.ones(n, dtype=np.bool_),
            "final_info": final,
            "_final_info": np.ones(n, dtype=np.bool_),
        }
        return (
            self._beta.astype(np.float32)[:, None],
            reward,
            np.ones(n, dtype=np.bool_),
            np.zeros(n, dtype=np.bool_),
            info,
        )

    def _finish(
        self, actions: NDArray[np.float32], beta: FloatArray
    ) -> tuple[FloatArray, dict[str, Any]]:
        """Rewards and ``final_info`` of the N episodes ending with ``actions``."""
        n = self.num_envs
        task = self.task
        beta_scalar = self._beta_scalar
        slow = task.reward_kind == "static" or self.full_info
        continued = task.reward_kind == "longitudinal_continued"
        if self._ordered:
            acts = self._actions(actions)
            if not self.task.clipped_keys:  # free keys: scaled by clean_batch
                acts = self.encoding.clean_batch(acts)
            m_long, (b, g, d, p), seq_legs = ordered_rows(acts, beta, self._geo)
        else:
            b, g, d, p = self.encoding.decode_batch(self._actions(actions), beta)
            m_long = batch_min_longitudinal_margin(b, g, d, p, validate=False)
            seq_legs = sequence_legs_batch(p)
        bad = None
        if task.check_interference:  # overlapping workspaces: Eq. 50-51 per gait
            bad = regular_min_clearance(b, g, p) < -EVENT_TOL
            m_long = np.where(bad, -np.inf, m_long)
        final: dict[str, Any] = {"beta": beta, "margin_longitudinal": m_long}
        gaits: list[GaitFormula] | None = None
        if slow:
            gaits = [GaitFormula(b[k, 0], g[k], d[k], p[k]) for k in range(self.num_envs)]
        if task.reward_kind == "static":
            assert gaits is not None
            margin = np.array([min_static_margin(gait) for gait in gaits])
            final["margin_static"] = margin
        elif continued:
            margin = continue_margins(m_long, b, g, d, p)
        else:
            margin = m_long
        if bad is not None:
            margin = np.where(bad, -np.inf, margin)
            final["interference"] = bad
        floored = ~(margin >= task.margin_floor)
        reward = np.maximum(margin, task.margin_floor)
        if task.scale != 1.0:
            reward *= task.scale
        final["floored"] = floored
        final["sequence_legs"] = seq_legs
        optimum = self._optima(beta, beta_scalar)
        final["optimum"] = optimum
        if task.reward_kind != "static":
            final["regret"] = optimum * task.scale - reward
        if gaits is not None and self.full_info:
            final["infos"] = [task.evaluate_gait(gait)[1] for gait in gaits]
        for key in list(final):
            final[f"_{key}"] = np.ones(n, dtype=np.bool_)
        return reward, final

    def _actions(self, actions: Any) -> NDArray[Any]:
        """``actions`` as an ``(N, dim)`` array of numbers (not copied)."""
        return numeric_actions(actions, (self.num_envs, self.encoding.dim))

    def get_state(self) -> dict[str, Any]:
        """What the next steps depend on, for exact checkpoints: the contexts of the
        pending observations (``beta``, None before the first ``reset``), whether they
        share one value, whether a NEXT_STEP reset is due, and the generator's state
        (``rng``, ``np_random.bit_generator.state``). Copies; ``set_state`` restores them."""
        return {
            "beta": None if self._beta is None else self._beta.copy(),
            "beta_scalar": self._beta_scalar,
            "pending_reset": self._pending_reset,
            "rng": copy.deepcopy(self.np_random.bit_generator.state),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore a ``get_state`` (same settings and ``num_envs``); a state without
        ``rng`` keeps the current generator."""
        beta = state["beta"]
        if beta is not None:
            beta = np.array(beta, dtype=np.float64)
            if beta.shape != (self.num_envs,):
                raise ValueError(
                    f"state['beta'] has shape {beta.shape}; this env has {self.num_envs} envs"
                )
        self._beta = beta
        scalar = state.get("beta_scalar")
        self._beta_scalar = None if scalar is None else float(scalar)
        self._pending_reset = bool(state.get("pending_reset", False))
        if state.get("rng") is not None:
            self.np_random.bit_generator.state = copy.deepcopy(state["rng"])

    def _optima(self, beta: FloatArray, beta_scalar: float | None = None) -> FloatArray:
        task = self.task
        if beta_scalar is not None:  # one value for all: the single env's, cached
            c = self._fixed_optimum
            if c is None or c[0] != beta_scalar:
                c = self._fixed_optimum = (beta_scalar, self._optima(beta[:1])[0])
            return np.full(beta.shape, c[1])
        if task.closed_form and bool(np.all(beta <= task.beta_high)):
            return task.closed_form_optima(beta)
        if not self.full_info:
            return np.full(beta.shape, np.nan)
        out = [task.optimum(float(x)) for x in beta]
        return np.array([np.nan if v is None else v for v in out])
