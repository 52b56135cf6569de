"""A missing extra gives one line naming the extra to install, never a raw traceback.

Each case runs in a subprocess with the optional module made unimportable
(``sys.modules[name] = None``, what Python does for a module that is not installed),
then takes the path that needs it: ``gym.make`` of the MuJoCo id, rendering, the SB3
vector env, video writing, the CLI's commands, the leaderboard figure.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from creep_env.extras import EXTRA_MODULES, MissingExtra, needs_extra, require

ROOT = Path(__file__).resolve().parents[1]
CRAWL = (
    '{"beta": [0.9, 0.9, 0.9, 0.9], "gamma": [0.9, 0.9, 0, 0], '
    '"delta": [0.25, -0.25, 0.25, -0.25], "phi": [0, 0.5, 0.9, 0.4]}'
)


def _run(missing: list[str], code: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``code`` in a fresh interpreter in which ``missing`` cannot be imported."""
    blocked = "".join(f"sys.modules[{m!r}] = None\n" for m in missing)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
    env.pop("CREEP_TRACEBACK", None)
    return subprocess.run(
        [sys.executable, "-c", f"import sys\n{blocked}{code}"],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=300,
        check=False,
    )


def _cli(missing: list[str], argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return _run(missing, f"from creep_env.cli import main\nsys.exit(main({argv!r}))", cwd)


def _hint(extra: str, module: str) -> str:
    return f"needs the [{extra}] extra ({module} is missing): pip install 'creep_env[{extra}]'"


CLI_CASES = [
    (["mujoco"], ["probe", "g.json", "--t", "0.1"], "physics", "mujoco"),
    (["mujoco"], ["walk", "g.json"], "physics", "mujoco"),
    (["mujoco"], ["render", "g.json", "--out", "v.gif"], "physics", "mujoco"),
    (["torch"], ["train", "--config", "configs/default.yaml"], "train", "torch"),
    (
        ["stable_baselines3"],
        ["baseline", "random", "--config", "configs/random.yaml"],
        "train",
        "stable_baselines3",
    ),
    (["yaml"], ["sweep", "s.yaml"], "train", "yaml"),
    (["ray"], ["sweep", "s.yaml", "--backend", "ray"], "ray", "ray"),
    (["matplotlib"], ["compare", "runs", "--out", "cmp"], "train", "matplotlib"),
    (
        ["cma"],
        ["baseline", "cma", "--config", "configs/cma.yaml", "--out", "cma_run"],
        "train",
        "cma",
    ),
    (
        ["tensorboard"],
        ["train", "--config", "configs/default.yaml", "--out", "tb_run"],
        "train",
        "tensorboard",
    ),
]


@pytest.mark.parametrize(("missing", "argv", "extra", "module"), CLI_CASES)
def test_cli_names_the_missing_extra_in_one_line(
    tmp_path: Path, missing: list[str], argv: list[str], extra: str, module: str
) -> None:
    (tmp_path / "g.json").write_text(CRAWL, encoding="utf-8")
    (tmp_path / "configs").symlink_to(ROOT / "configs")
    (tmp_path / "s.yaml").write_text(
        "out: sweep_out\nseeds: 1\ngroups:\n  - config: configs/oracle.yaml\n", encoding="utf-8"
    )
    res = _cli(missing, argv, tmp_path)
    assert res.returncode == 2, res.stderr
    assert _hint(extra, module) in res.stderr
    assert res.stderr.count("\n") == 1 and "Traceback" not in res.stderr
    assert "internal error" not in res.stderr
    assert not {"cma_run", "tb_run", "sweep_out", "cmp"} & {p.name for p in tmp_path.iterdir()}


LIBRARY_CASES = [
    (
        ["mujoco"],
        "import gymnasium as gym\ngym.make('creep_env:creep_env/CreepingGaitMujoco-v0')",
        "physics",
        "mujoco",
    ),
    (
        ["matplotlib"],
        "import gymnasium as gym\n"
        "env = gym.make('creep_env:creep_env/CreepingGait-v0', render_mode='rgb_array')\n"
        "env.reset(seed=0)\nenv.render()",
        "plot",
        "matplotlib",
    ),
    (
        ["matplotlib"],
        "import gymnasium as gym\n"
        "env = gym.make('creep_env:creep_env/CreepingGaitWalk-v0', render_mode='rgb_array')\n"
        "env.reset(seed=0)\nenv.render()",
        "plot",
        "matplotlib",
    ),
    (
        ["torch"],
        "from agents.config import load_config\nfrom agents.train import train\n"
        f"train(load_config({str(ROOT / 'configs' / 'default.yaml')!r}), 'run')",
        "train",
        "torch",
    ),
    (["stable_baselines3"], "import creep_env.envs.sb3", "train", "stable_baselines3"),
    (["stable_baselines3"], "import creep_env.envs.walk_sb3", "train", "stable_baselines3"),
    (
        ["imageio"],
        "import numpy as np\nfrom creep_env.physics.render import write_video\n"
        "write_video([np.zeros((8, 8, 3), np.uint8)], 'v.gif', 10)",
        "physics",
        "imageio",
    ),
    (
        ["matplotlib"],
        "from pathlib import Path\nfrom agents.leaderboard import figure\n"
        "figure({'cells': [], 'overall': []}, Path('x.png'))",
        "train",
        "matplotlib",
    ),
]


@pytest.mark.parametrize(("missing", "code", "extra", "module"), LIBRARY_CASES)
def test_library_raises_missing_extra(
    tmp_path: Path, missing: list[str], code: str, extra: str, module: str
) -> None:
    """The error is ``MissingExtra``: an ImportError and Gymnasium's DependencyNotInstalled."""
    probe = (
        "import gymnasium\nfrom creep_env.extras import MissingExtra\ntry:\n"
        + "".join(f"    {line}\n" for line in code.splitlines())
        + "except MissingExtra as exc:\n"
        "    assert isinstance(exc, ImportError)\n"
        "    assert isinstance(exc, gymnasium.error.DependencyNotInstalled)\n"
        "    print(exc)\n    sys.exit(3)\n"
    )
    res = _run(missing, probe, tmp_path)
    assert res.returncode == 3, res.stderr
    assert _hint(extra, module) in res.stdout


def test_leaderboard_main_is_one_line_without_matplotlib(tmp_path: Path) -> None:
    code = f"from agents.leaderboard import main\nsys.exit(main([{str(tmp_path)!r}, '--out', 'o']))"
    res = _run(["matplotlib"], code, tmp_path)
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    assert _hint("train", "matplotlib") in res.stderr and not (tmp_path / "o").exists()


def test_needs_extra_passes_other_import_errors_through() -> None:
    with pytest.raises(ModuleNotFoundError, match="no_such_module_xyz"), needs_extra("plot", "x"):
        import no_such_module_xyz  # type: ignore[import-not-found]  # noqa: F401
    with pytest.raises(ValueError, match="unknown extra 'plots'"), needs_extra("plots", "x"):
        pass
    require("plot", "figures")  # installed here: no error


def test_needs_extra_names_the_extra_that_has_the_module(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(MissingExtra, match=r"\[ray\] extra \(ray is missing\)") as info:
        require("train", "a sweep", "ray")  # ray is not in [train]: the hint says [ray]
    assert info.value.extra == "ray" and info.value.module == "ray"


def test_extra_modules_match_pyproject() -> None:
    """Every module named here belongs to a package its extra lists in pyproject.toml."""
    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"][
        "optional-dependencies"
    ]
    package = {"yaml": "pyyaml", "PIL": "pillow"}

    def norm(name: str) -> str:
        return name.replace("_", "-").lower()

    for extra, modules in EXTRA_MODULES.items():
        listed = {norm(r.split(">")[0].split("<")[0].split("=")[0]) for r in extras[extra]}
        for m in modules:
            assert norm(package.get(m, m)) in listed, (extra, m)
