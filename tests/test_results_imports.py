"""Results scripts use only the public API: every name a results/**/*.py imports from
``agents`` or ``creep_env`` is in that module's ``__all__`` (issue 22 item 6), so a
refactor of the internals cannot silently break ``make results``."""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((REPO / "results").rglob("*.py"))
PACKAGES = ("agents", "creep_env")
# Names a script needs that its module does not export yet, each with who exports it.
# An entry must still be imported (test below), so it is removed once the name is public.
PENDING_EXPORT: dict[tuple[str, str, str], str] = {}
# (results/raw/critic.py's scheduled_log_std is exported by agents.extensions.exploration)


def _module_file(module: str) -> Path | None:
    base = REPO.joinpath(*module.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


@functools.cache
def _exported(module: str) -> frozenset[str] | None:
    """The literal ``__all__`` of a module of this repository (read, not imported, so the
    test needs no optional extra), or None if it has none."""
    path = _module_file(module)
    assert path is not None, f"no module {module} in this repository"
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        targets = node.targets if isinstance(node, ast.Assign) else []
        if any(isinstance(t, ast.Name) and t.id == "__all__" for t in targets):
            return frozenset(ast.literal_eval(node.value))  # type: ignore[union-attr]
    return None


def _imports(script: Path) -> list[tuple[str, str, int]]:
    """(module, name, line) of every ``from agents... / creep_env... import name``."""
    out = []
    for node in ast.walk(ast.parse(script.read_text(encoding="utf-8"))):
        if (
            isinstance(node, ast.ImportFrom)
            and node.module
            and node.level == 0
            and node.module.split(".")[0] in PACKAGES
        ):
            out += [(node.module, alias.name, node.lineno) for alias in node.names]
    return out


def test_the_scripts_are_found() -> None:
    assert len(SCRIPTS) >= 20 and any(_imports(s) for s in SCRIPTS)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: str(p.relative_to(REPO)))
def test_script_imports_only_exported_names(script: Path) -> None:
    where = script.relative_to(REPO)
    for module, name, line in _imports(script):
        assert not name.startswith("_"), f"{where}:{line}: imports the private {module}.{name}"
        if _module_file(f"{module}.{name}") is not None:
            continue  # a public submodule (from creep_env import envs)
        if (str(where), module, name) in PENDING_EXPORT:
            continue
        exported = _exported(module)
        assert exported is not None, f"{where}:{line}: {module} has no __all__"
        assert name in exported, f"{where}:{line}: {module}.{name} is not in its __all__"


@pytest.mark.parametrize("entry", sorted(PENDING_EXPORT), ids=str)
def test_pending_exports_are_still_needed(entry: tuple[str, str, str]) -> None:
    script, module, name = entry
    assert (module, name) in {(m, n) for m, n, _ in _imports(REPO / script)}, (
        f"{script} no longer imports {module}.{name}: drop it from PENDING_EXPORT"
    )
    exported = _exported(module) or frozenset()
    assert name not in exported, f"{module} now exports {name}: drop it from PENDING_EXPORT"
