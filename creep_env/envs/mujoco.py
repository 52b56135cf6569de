"""``creep_env/CreepingGaitMujoco-v0``: design a gait, scored by walking it in MuJoCo."""

from __future__ import annotations

import math
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from creep_env.envs.creeping_gait import GaitTask, open_episode_beta
from creep_env.gait import GaitFormula
from creep_env.margins import min_longitudinal_margin, min_static_margin
from creep_env.physics.model import Machine, MachineSpec
from creep_env.physics.trajectory import foot_targets
from creep_env.physics.walk import PERIOD_S, WalkResult, walk
from creep_env.spec import TaskSpec, arguments_table, with_arguments_table

__all__ = ["CreepingGaitMujocoEnv"]

DEFAULT_CYCLES = 1.0
DEFAULT_STRIDE_M = 0.4
SPEC_EXCLUDED = ("stride_length", "full_info", "static_info")
"""Settings of ``creep_env.spec.TaskSpec`` this environment does not take."""
PHYSICAL_REWARDS = ("longitudinal", "static")
"""Values of ``reward=`` a MuJoCo walk measures (not ``"longitudinal_continued"``)."""
ARGUMENTS_TABLE = arguments_table(
    exclude=SPEC_EXCLUDED,
    extra=[
        ("cycles", "float", repr(DEFAULT_CYCLES), "gait cycles walked per episode"),
        ("period_s", "float", repr(PERIOD_S), "duration of one cycle, seconds"),
        ("stride_m", "float", repr(DEFAULT_STRIDE_M), "the machine's stride, metres"),
        ("render_mode", "str \\| None", "None", '"rgb_array" (a MuJoCo frame)'),
        ("width", "int", "640", "frame width, pixels"),
        ("height", "int", "480", "frame height, pixels"),
    ],
)
"""The Arguments table of ``CreepingGaitMujocoEnv`` (a test compares its docstring)."""

ObsArray = NDArray[np.float32]


def _json_float(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


class CreepingGaitMujocoEnv(gym.Env[ObsArray, NDArray[np.float32]]):
    r"""## Description

    ``creep_env/CreepingGait-v0`` with the reward measured by physics instead of
    computed from the formula. One episode is one gait design: ``reset`` gives the
    duty factor beta, one ``step`` takes a whole gait (the same actions as
    CreepingGait-v0, decoded by ``creep_env.envs.encodings.make_encoding``); the
    machine of Definition 1 (``creep_env.physics.model``) then walks it in MuJoCo for
    ``cycles`` cycles, quasi-statically, and the reward is the smallest stability
    margin measured along the way from MuJoCo's foot-floor contacts and the
    machine's centre of mass (``creep_env.physics.walk``). A gait whose margin is
    positive walks; one whose margin is negative tips over (Theorem 1).

    Legs: odd on the left, even on the right, front to back in pairs. Lengths in
    strides, time in cycles; the machine's stride is ``stride_m`` metres.

    ## Action Space

    The action space of CreepingGait-v0 with the same arguments: ``Box(-1, 1, (d,),
    float32)`` with ``d = 3n - 1`` (``encoding="ordered"``) or ``2n - 1``
    (``"raw"``); see that environment's tables and ``creep_env.envs.encodings``.

    ## Observation Space

    A ``Box(0, 1, (1,), float32)``: the episode's context.

    | Index | Observation          | Min | Max |
    |-------|----------------------|-----|-----|
    | 0     | duty factor beta     | 0   | 1   |

    ## Rewards

    ``reward = max(m, margin_floor)``. If the machine walks the episode statically
    stable (``info["stable"]``: no tip, and the measured longitudinal margin never
    below zero), ``m`` is the minimum over the rollout of the measured longitudinal
    margin (Def. 10; ``reward="static"``: the static margin, Def. 4), in strides,
    sampled every 0.001 cycles away from the footfall events
    (``creep_env.physics.walk``). Otherwise the machine tipped (``info["tipped"]``:
    body tilt above 0.05 rad or the body on the floor) or rocked with its COG outside
    the measured support pattern: what follows is a fall, not the gait, and the whole
    episode is scored by the formula, ``m = min(kinematic minimum margin, 0)``. So an
    unstable gait never scores above its kinematic margin (nor above zero), and one
    that tips early is not spared the rest of its cycle. No shaping. Over random creeping gaits
    the reward ranks gaits as CreepingGait-v0 does (Spearman >= 0.95 at each beta,
    ``results/physics/reward_rank.md``).

    ## Starting State

    As CreepingGait-v0: beta is ``beta`` or drawn from ``beta_range`` with
    ``self.np_random``; ``reset(options={"beta": b})`` sets it. The machine starts
    each rollout at rest in the gait's pose at ``walk.start_time(gait)`` and is
    launched at walking speed (``Machine.launch``).

    ## Episode End

    Every episode is one step: ``terminated=True``, never truncated. Stepping again
    before ``reset()`` raises ``gymnasium.error.ResetNeeded``, as in CreepingGait-v0.

    ## Info

    ``step`` returns: ``beta``; ``gait`` (dict of lists); ``sequence``; ``gait_name``;
    ``tipped``; ``stable`` (no tip and no negative measured margin); ``tip_time``
    (cycles, or None); ``margin_longitudinal`` and
    ``margin_static`` (measured minima, strides; None for ``-inf``); ``floored``;
    ``kinematic_margin_longitudinal`` and ``kinematic_margin_static`` (the formula's
    exact minima, for comparison); ``distance_strides`` (forward travel);
    ``max_tilt_rad``; ``cycles`` (walked); ``sim_time_s``. ``reset`` returns
    ``{"beta": beta}``.

    ## Arguments

    {ARGUMENTS_TABLE}

    The settings are those of CreepingGait-v0 (``creep_env.spec.TaskSpec``) without
    ``stride_length``, ``full_info`` and ``static_info``; ``reward`` is
    ``"longitudinal"`` or ``"static"`` (the continued margin is not a measurement).

    ## Version History

    * v0: initial version.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 1}  # noqa: RUF012

    def __init__(
        self,
        *,
        cycles: float = DEFAULT_CYCLES,
        period_s: float = PERIOD_S,
        stride_m: float = DEFAULT_STRIDE_M,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        **settings: Any,
    ) -> None:
        spec = TaskSpec.from_kwargs(settings, exclude=SPEC_EXCLUDED, who="CreepingGaitMujoco-v0")
        if spec.reward not in PHYSICAL_REWARDS:
            # the continued margin is a number for gaits that have no support: nothing a
            # walk in MuJoCo measures
            raise ValueError(
                f"CreepingGaitMujoco-v0: reward = {spec.reward!r} is not measured in physics;"
                f" choose one of {', '.join(map(repr, PHYSICAL_REWARDS))}"
            )
        self.task = GaitTask(spec.replace(full_info=False, static_info=False))
        for name, value in (("cycles", cycles), ("period_s", period_s), ("stride_m", stride_m)):
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{name} must be a number, got {value!r}")
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value} must be a positive number")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode = {render_mode!r}; choose 'rgb_array' or None")
        for name, px in (("width", width), ("height", height)):
            if isinstance(px, bool) or not isinstance(px, int) or not 16 <= px <= 1280:
                raise ValueError(f"{name} = {px!r} must be an int in [16, 1280] pixels")
        self.cycles = float(cycles)
        self.period_s = float(period_s)
        self.render_mode = render_mode
        self.width, self.height = width, height
        self.encoding = self.task.encoding
        self.action_space = self.encoding.action_space
        # Box is generic over its dtype, Env over the observation array: same object
        self.observation_space = self.task.observation_space()  # type: ignore[assignment]
        self.machine = Machine(MachineSpec(self.task.geometry, stride_m=float(stride_m)))
        self._renderer: Any = None
        self._beta: float | None = None
        self._ended = False
        self.last_walk: WalkResult | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        """Start an episode: draw (or set) the duty factor; observation ``[beta]``."""
        super().reset(seed=seed)
        if options and "beta" in options:
            beta = self.task.check_beta(options["beta"])
        else:
            beta = self.task.sample_beta(self.np_random)
        self._beta = beta
        self._ended = False
        self.last_walk = None
        return np.array([beta], dtype=np.float32), {"beta": beta}

    def reward_of(self, result: WalkResult, gait: GaitFormula) -> tuple[float, bool]:
        """``(reward, floored)`` of a rollout of ``gait`` (see Rewards)."""
        static = self.task.reward_kind == "static"
        if not result.stable:
            # the machine tipped, or its COG left the measured support pattern: what
            # follows is a fall or a rock on lifted feet, not the gait; the episode is
            # scored by the formula, and an unstable gait never scores above its
            # kinematic margin, nor above zero
            kin = min_static_margin(gait) if static else min_longitudinal_margin(gait)
            m = min(kin, 0.0)
        else:
            m = result.min_margin_static if static else result.min_margin_longitudinal
        floor = self.task.margin_floor
        floored = not m >= floor
        return (floor if floored else float(m)), floored

    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[ObsArray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Walk one gait in MuJoCo; the episode ends (``terminated=True``)."""
        beta = open_episode_beta(self._beta, self._ended)
        gait = self.encoding.decode(action, beta)
        self._ended = True
        reward, info = self.score(gait)
        info = {"beta": beta, **info}
        return np.array([beta], dtype=np.float32), reward, True, False, info

    def score(self, gait: GaitFormula) -> tuple[float, dict[str, Any]]:
        """Walk ``gait`` in MuJoCo as ``step`` does; ``(reward, info)`` without
        ``beta`` (any gait of the machine's legs, e.g. Eq. 78, not only decoded ones)."""
        result = walk(gait, self.cycles, machine=self.machine, period_s=self.period_s)
        self.last_walk = result
        reward, floored = self.reward_of(result, gait)
        info: dict[str, Any] = {
            "gait": gait.to_dict(),
            "sequence": gait.sequence,
            "gait_name": gait.name,
            "tipped": result.tipped,
            "stable": result.stable,
            "tip_time": result.tip_time,
            "margin_longitudinal": _json_float(result.min_margin_longitudinal),
            "margin_static": _json_float(result.min_margin_static),
            "floored": floored,
            "kinematic_margin_longitudinal": _json_float(min_longitudinal_margin(gait)),
            "kinematic_margin_static": _json_float(min_static_margin(gait)),
            "distance_strides": result.distance_strides,
            "max_tilt_rad": result.max_tilt_rad,
            "cycles": result.cycles,
            "sim_time_s": result.sim_time_s,
        }
        return reward, info

    def _pose_for_render(self, gait: GaitFormula) -> None:
        spec = self.machine.spec
        self.machine.pose(foot_targets(gait, 0.0, spec.stride_m, spec.lift_height_m))

    def render(self) -> NDArray[np.uint8] | None:
        """``rgb_array``: the machine as the last rollout left it (uint8 ``(H, W, 3)``),
        with the measured support pattern and the COG projection drawn on the floor."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; returning None")
            return None
        from creep_env.physics.render import FrameRenderer

        if self._renderer is None:
            self._renderer = FrameRenderer(self.machine, self.width, self.height)
        if self.last_walk is None and self.machine.data.time == 0.0:
            # nothing walked yet: show the pose at t = 0 of the action 0 gait
            beta = self._beta if self._beta is not None else self.task.beta
            zero = np.zeros(self.encoding.dim, dtype=np.float32)
            self._pose_for_render(self.encoding.decode(zero, beta))
        frame: NDArray[np.uint8] = self._renderer.render()
        return frame

    def __getstate__(self) -> dict[str, Any]:
        """The environment without its renderer (an OpenGL context cannot be pickled;
        ``render`` builds a new one when asked)."""
        return {**self.__dict__, "_renderer": None}

    def close(self) -> None:
        """Free the renderer's OpenGL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        super().close()


with_arguments_table(CreepingGaitMujocoEnv, ARGUMENTS_TABLE)
