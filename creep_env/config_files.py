"""The maintained experiment configs, found by name: ``creep train --config ppo_ordered``.

The files of the checkout's top-level ``configs/`` ship in the wheel as package data
(``creep_env/configs``, mapped by setup.py), so a name such as ``default`` or
``benchmark/ppo`` works outside a checkout too. A path that exists is always taken as
it is; a path under ``configs/`` that does not exist here (a docs command run outside
the checkout) falls back to the shipped file of the same name.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["ConfigNotFoundError", "config_dir", "config_names", "find_config", "resolve_config"]

_PACKAGE = Path(__file__).resolve().parent
_SUFFIX = ".yaml"
_SUFFIXES = (".yaml", ".yml")  # ours, and rl_zoo3's (configs/zoo/*.yml)
_PREFIX = "configs/"


class ConfigNotFoundError(ValueError):
    """A config reference that is neither a file nor a maintained config's name."""


def config_dir() -> Path | None:
    """The folder of the maintained configs: the installed package's data (a wheel), else
    the top-level ``configs/`` of the checkout this package was imported from, else None."""
    shipped = _PACKAGE / "configs"
    if (shipped / "default.yaml").is_file():
        return shipped
    checkout = _PACKAGE.parent
    here = checkout / "configs"
    if (checkout / "pyproject.toml").is_file() and (here / "default.yaml").is_file():
        return here
    return None


def config_names() -> list[str]:
    """The names ``find_config`` knows: top-level stems, then ``benchmark/<stem>``."""
    folder = config_dir()
    if folder is None:
        return []
    top = sorted(p.stem for p in folder.glob(f"*{_SUFFIX}"))
    bench = sorted(f"benchmark/{p.stem}" for p in (folder / "benchmark").glob(f"*{_SUFFIX}"))
    return top + bench


def find_config(ref: str | Path) -> Path | None:
    """The file ``ref`` means, or None: ``ref`` itself if it is a file, else the
    maintained config named ``ref`` (``ppo_ordered``, ``ppo_ordered.yaml``,
    ``configs/ppo_ordered.yaml``, ``benchmark/ppo`` and ``zoo/td3.yml`` all work)."""
    path = Path(ref)
    if path.is_file():
        return path
    folder = config_dir()
    text = path.as_posix()
    if folder is None or not text or path.is_absolute():
        return None
    name = text.removeprefix(_PREFIX)
    candidate = folder / (name if Path(name).suffix in _SUFFIXES else name + _SUFFIX)
    inside = candidate.resolve().is_relative_to(folder.resolve())  # no "../" escapes
    return candidate if inside and candidate.is_file() else None


def resolve_config(ref: str | Path) -> Path:
    """``find_config``, or a one-line ``ConfigNotFoundError`` that lists the names."""
    found = find_config(ref)
    if found is not None:
        return found
    names = config_names()
    known = f"config names: {', '.join(names)}" if names else "no maintained configs found"
    raise ConfigNotFoundError(f"{ref}: no such file, nor a config name ({known})")
