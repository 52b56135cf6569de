"""The ``creep`` command line: thin wrappers over the library.

Each command group lives in its own module with a ``register(subparsers)``
function; heavy dependencies (torch, MuJoCo, Ray) are imported inside the
handlers, so ``creep margin`` and ``creep table`` need only the core package.
Bad input gives one line on stderr and exit status 2; set ``CREEP_TRACEBACK=1``
to see the traceback of an unexpected error.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

__all__ = ["CommandError", "build_parser", "main"]

_COMMAND_MODULES = (
    "creep_env.cli.core",
    "creep_env.cli.agents",
    "creep_env.cli.physics",
    "creep_env.cli.sweep",
    "creep_env.cli.walk",
)


class CommandError(Exception):
    """A user error in a command: printed as one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose usage errors are one line (``--help`` shows the usage)."""

    def error(self, message: str) -> NoReturn:
        text = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {text} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``creep`` parser with every command group that is installed."""
    parser = _Parser(
        prog="creep",
        description="Creeping gaits of legged machines: exact margins, the optimum, agents.",
    )
    from creep_env import __version__

    parser.add_argument("--version", action="version", version=f"creep_env {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in _COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name is not None and exc.name.startswith("creep_env.cli"):
                continue
            raise
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``creep``; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status: int = args.handler(args)
    except KeyboardInterrupt:
        print("creep: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Exception as exc:
        if os.environ.get("CREEP_TRACEBACK"):
            raise
        message = " ".join(str(exc).split()) or type(exc).__name__
        from creep_env.extras import MissingExtra  # here: the CLI starts without gymnasium

        known = CommandError | ValueError | OSError | MissingExtra
        kind = "" if isinstance(exc, known) else "internal error: "
        print(f"creep {args.command}: error: {kind}{message}", file=sys.stderr)
        return 2
    return status
