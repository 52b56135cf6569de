"""The registered tasks: every id works from a fresh interpreter through the
module-prefix id and passes Gymnasium's checker with warnings as errors."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys

import gymnasium as gym
import pytest

from creep_env.envs import (
    CONTEXT_ENV_ID,
    ENV_ID,
    ENV_IDS,
    MUJOCO_ENV_ID,
    SCORED_IDS,
    TASK_KWARGS,
    WALK_ENV_ID,
)

FRESH = r"""
import json, sys, warnings
warnings.simplefilter("error")
import gymnasium as gym
from gymnasium.utils.env_checker import check_env
env_id = sys.argv[1]
assert "creep_env" not in sys.modules
env = gym.make("creep_env:" + env_id)
check_env(env.unwrapped)
obs, info = env.reset(seed=0)
obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
print(json.dumps({"obs": obs.shape, "act": env.action_space.shape, "term": terminated,
                  "trunc": truncated, "beta": info.get("beta"),
                  "wrappers": str(env).count("<")}))
"""


def _ready(env_id: str) -> bool:
    return env_id != MUJOCO_ENV_ID or importlib.util.find_spec("mujoco") is not None


@pytest.mark.parametrize(  # a fresh interpreter each (~3-4 s): the default id by default
    "env_id", [i if i == ENV_ID else pytest.param(i, marks=pytest.mark.slow) for i in SCORED_IDS]
)
def test_fresh_interpreter_module_prefix_make_and_check_env(env_id: str) -> None:
    if not _ready(env_id):
        pytest.skip("mujoco not installed")
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    out = subprocess.run(
        [sys.executable, "-c", FRESH, env_id],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert res["trunc"] is False
    if env_id == WALK_ENV_ID:  # many steps per episode, a 28-dimensional state
        assert res["obs"] == [28]
        return
    assert res["obs"] == [1]
    assert res["term"] is True
    if env_id == CONTEXT_ENV_ID:
        assert 0.76 <= res["beta"] <= 0.98
    else:
        assert res["beta"] == pytest.approx(0.9)


def test_plain_id_needs_the_import() -> None:
    """Gymnasium >= 1.0 loads no entry-point plugins: without the import (or the module
    prefix) the namespace is unknown. This is why the docs lead with the prefix."""
    code = (
        "import gymnasium as gym\n"
        "try:\n"
        "    gym.make('creep_env/CreepingGait-v0')\n"
        "except gym.error.NamespaceNotFound:\n"
        "    print('NamespaceNotFound')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "NamespaceNotFound", out.stderr[-2000:]


@pytest.mark.parametrize("env_id", [i for i in ENV_IDS if i != MUJOCO_ENV_ID])
def test_id_is_its_documented_configuration(env_id: str) -> None:
    env = gym.make(env_id)
    task = env.unwrapped.task
    kw = TASK_KWARGS[env_id]
    assert task.n_legs == kw.get("n_legs", 4)
    assert task.spec.encoding == kw.get("encoding", "ordered")
    assert task.beta_range == kw.get("beta_range")
    assert task.full_info == kw.get("full_info", True)
    if task.beta_range is None:
        assert task.beta == 0.9
    venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    assert venv.unwrapped.task.n_legs == task.n_legs
    assert venv.single_action_space == env.action_space


def test_docs_list_every_id() -> None:
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "benchmark.md").read_text()
    for env_id in SCORED_IDS:
        assert f"`{env_id}`" in text


def test_benchmark_doc_python_blocks_run() -> None:
    """Every Python block of docs/benchmark.md runs as written."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "benchmark.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 2
    for block in blocks:
        exec(compile(block, "docs/benchmark.md", "exec"), {})
