"""``creep_env.spec.TaskSpec``: the one place of the task's settings, and everything
derived from it (the environments, the config checks, the docs' Arguments tables)."""

from __future__ import annotations

import inspect
import textwrap
from pathlib import Path

import pytest

from agents.config import ConfigError, config_from_dict
from creep_env.envs.creeping_gait import ARGUMENTS_TABLE, CreepingGaitEnv, GaitTask
from creep_env.envs.encodings import ENCODINGS
from creep_env.envs.vector import CreepingGaitVectorEnv
from creep_env.geometry import LegGeometry
from creep_env.spec import ENCODING_NAMES, SettingError, TaskSpec, arguments_table

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _doc_table(cls: type) -> str:
    doc = textwrap.dedent("    " + inspect.getdoc(cls).split("## Arguments", 1)[1])  # type: ignore[union-attr]
    return "\n".join(line for line in doc.strip().splitlines() if line.startswith("|"))


def test_docstring_and_docs_tables_are_the_generated_one() -> None:
    assert _doc_table(CreepingGaitEnv) == ARGUMENTS_TABLE
    assert ARGUMENTS_TABLE in (DOCS / "environment.md").read_text(encoding="utf-8")
    assert ARGUMENTS_TABLE.startswith(arguments_table())


def test_mujoco_docstring_table_is_the_generated_one() -> None:
    pytest.importorskip("mujoco")
    from creep_env.envs.mujoco import ARGUMENTS_TABLE as MJ_TABLE
    from creep_env.envs.mujoco import CreepingGaitMujocoEnv

    assert _doc_table(CreepingGaitMujocoEnv) == MJ_TABLE
    assert "stride_length" not in MJ_TABLE and "| snap_tol |" in MJ_TABLE


def test_every_setting_is_a_keyword_of_the_env_and_reaches_the_task() -> None:
    spec = TaskSpec(beta=0.8, encoding="raw", margin_floor=-0.5, stride_length=2.0)
    env = CreepingGaitEnv(**spec.kwargs())
    assert env.task.spec == spec
    assert TaskSpec(**spec.kwargs()) == spec
    assert env.task.scale == 2.0 and env.task.margin_floor == -0.5
    assert spec.geometry == LegGeometry.default(4)


def test_encoding_names_are_the_encodings() -> None:
    assert tuple(ENCODINGS) == ENCODING_NAMES


@pytest.mark.parametrize(
    ("kwargs", "setting"),
    [
        ({"beta": 1.5}, "beta"),
        ({"beta": 0.7}, "beta"),
        ({"beta_range": (0.6, 0.9)}, "beta_range"),
        ({"n_legs": 5}, "n_legs"),
        ({"snap_tol": 0.3}, "snap_tol"),
        ({"geometry": LegGeometry.default(6)}, "geometry"),
        ({"static_info": 1}, "static_info"),
    ],
)
def test_errors_name_the_setting(kwargs: dict[str, object], setting: str) -> None:
    with pytest.raises(SettingError) as err:
        TaskSpec(**kwargs)  # type: ignore[arg-type]
    assert err.value.setting == setting


def test_unknown_keywords_are_one_line_errors() -> None:
    with pytest.raises(ValueError, match="no setting 'betta'; known: beta"):
        CreepingGaitEnv(betta=0.9)
    with pytest.raises(ValueError, match="no setting 'static_info'"):
        CreepingGaitVectorEnv(2, static_info=True)


def test_gait_task_takes_a_spec_or_keywords() -> None:
    assert GaitTask(TaskSpec(beta=0.8)).beta == GaitTask(beta=0.8).beta == 0.8
    with pytest.raises(ValueError, match="not both"):
        GaitTask(TaskSpec(), beta=0.8)


def _env_cfg(env: dict[str, object]) -> dict[str, object]:
    return {"env": env}


def test_config_accepts_what_the_env_accepts_and_rejects_what_it_rejects() -> None:
    # issue 9: the config used to reject raw at beta 0.6 and accept n_legs 6 at beta 0.8
    cfg = config_from_dict(_env_cfg({"encoding": "raw", "beta": 0.6}))
    assert cfg.env.beta == 0.6
    CreepingGaitEnv(**cfg.env_kwargs())
    with pytest.raises(ConfigError, match=r"key 'env\.beta'.*creeping threshold"):
        config_from_dict(_env_cfg({"n_legs": 6, "beta": 0.8}))
    with pytest.raises(ValueError, match="creeping threshold"):
        CreepingGaitEnv(n_legs=6, beta=0.8)
    with pytest.raises(ConfigError, match=r"key 'env\.beta_range'"):
        config_from_dict(_env_cfg({"beta": None, "beta_range": [0.7, 0.9]}))
    with pytest.raises(ConfigError, match=r"key 'env\.kwargs'.*margin_floor"):
        config_from_dict(_env_cfg({"kwargs": {"margin_floor": 1.0}}))
    with pytest.raises(ConfigError, match=r"key 'env\.kwargs'.*no setting 'oops'"):
        config_from_dict(_env_cfg({"kwargs": {"oops": 1}}))
