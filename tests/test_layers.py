"""Layering: no import cycles between project modules (counting imports inside
functions), and the model imports without Gymnasium while ``import creep_env`` still
registers the environments."""

from __future__ import annotations

import ast
import importlib
import importlib.util
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("creep_env", "agents")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _import_graph() -> dict[str, set[str]]:
    """Module -> project modules it imports anywhere in its body (an import of a
    package's attribute counts as an import of the package)."""
    files = {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        deps: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [f"{node.module}.{a.name}" for a in node.names] + [node.module]
            for t in targets:
                while t and t not in files:
                    t = t.rpartition(".")[0]
                if t and t != name and not name.startswith(t + "."):  # not its own package
                    deps.add(t)
        graph[name] = deps
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            if state.get(d) == 1:
                return [*stack[stack.index(d) :], d]
            if d not in state and (found := visit(d)):
                return found
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_no_import_cycles() -> None:
    graph = _import_graph()
    assert "creep_env.engine" in graph["creep_env.envs.vector"]  # the scan sees imports
    cycle = _cycle(graph)
    assert cycle is None, " -> ".join(cycle or [])


def _run(code: str) -> str:
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    return out.stdout.strip()


def test_model_imports_without_gymnasium() -> None:
    code = (
        "import sys, creep_env.gait, creep_env.margins, creep_env.oracle, creep_env.batch\n"
        "print('gymnasium' in sys.modules)"
    )
    assert _run(code) == "False"


def test_import_creep_env_registers_before_or_after_gymnasium() -> None:
    check = "print('creep_env/CreepingGait-v0' in gym.registry)"
    assert _run(f"import creep_env, gymnasium as gym; {check}") == "True"
    assert _run(f"import gymnasium as gym, creep_env; {check}") == "True"


def test_physics_sits_below_the_environments() -> None:
    """No module of ``creep_env.physics`` imports an environment (the MuJoCo env is
    ``creep_env.envs.mujoco``, which imports the physics); only the old import path
    ``creep_env.physics.env`` forwards to it, lazily."""
    graph = _import_graph()
    assert "creep_env.physics.model" in graph["creep_env.envs.mujoco"]
    for module, deps in graph.items():
        if module.startswith("creep_env.physics") and module != "creep_env.physics.env":
            assert not any(d.startswith("creep_env.envs") for d in deps), (module, deps)
    code = "import sys, creep_env.physics.env\nprint('creep_env.envs.mujoco' in sys.modules)"
    assert _run(code) == "False"
    assert _run(
        "from creep_env.physics.env import CreepingGaitMujocoEnv as E; print(E.__module__)"
    ) == ("creep_env.envs.mujoco")


def test_benchmarks_use_public_names() -> None:
    """``benchmarks/`` imports only names its project modules export (``__all__``) and
    reads no private attribute of them, so a refactor of the internals cannot break a
    measurement silently."""
    bad: list[str] = []
    for path in sorted((ROOT / "benchmarks").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        modules: set[str] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                if node.module.split(".")[0] not in PACKAGES:
                    continue
                exported = getattr(importlib.import_module(node.module), "__all__", None)
                for alias in node.names:
                    sub = f"{node.module}.{alias.name}"
                    if _is_module(sub):
                        modules.add(alias.asname or alias.name)
                    elif alias.name.startswith("_") or (
                        exported is not None and alias.name not in exported
                    ):
                        bad.append(f"{path.name}: {sub}")
            elif isinstance(node, ast.Import):
                modules.update(a.asname or a.name for a in node.names)
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
                and isinstance(node.value, ast.Name)
                and node.value.id in modules
            ):
                bad.append(f"{path.name}: {node.value.id}.{node.attr}")
    assert not bad, bad


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False
