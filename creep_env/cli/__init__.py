"""The ``creep`` command line: thin wrappers over the library.

Each command group lives in its own module with a ``register(subparsers)``
function; heavy dependencies (torch, MuJoCo, Ray) are imported inside the
handlers, so ``creep margin`` and ``creep table`` need only the core package.
Bad input gives one line on stderr and exit status 2; set ``CREEP_TRACEBACK=1``
to see the traceback of an unexpected error.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import os
import sys
from collections.abc import Sequence
from typing import Any, NoReturn, TextIO

__all__ = ["CommandError", "build_parser", "main"]

_COMMAND_MODULES = (
    "creep_env.cli.core",
    "creep_env.cli.agents",
    "creep_env.cli.physics",
    "creep_env.cli.sweep",
    "creep_env.cli.walk",
    "creep_env.cli.terrain",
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


class _GuardedStdout:
    """``sys.stdout`` while a command runs: when the reader goes away (``| head -1``, a
    closed stream, a full disk) the printing stops, not the work, so a sweep or a demo
    still finishes and writes its files; ``main`` then exits non-zero (141, as a shell
    reports a SIGPIPE, or 1 for another write error) with one line on stderr."""

    def __init__(self, inner: TextIO | None) -> None:
        self._inner = inner
        self.failure: OSError | None = (
            None if inner is not None else BrokenPipeError(errno.EPIPE, "standard output is closed")
        )

    def _lost(self, exc: OSError) -> None:
        self.failure = exc
        with contextlib.suppress(OSError, ValueError, AttributeError):
            # later writes (and the interpreter's last flush) go nowhere, quietly
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._inner.fileno())  # type: ignore[union-attr]
            os.close(devnull)

    def write(self, text: str) -> int:
        """Write ``text`` unless the output was lost."""
        if self.failure is None and self._inner is not None:
            try:
                return self._inner.write(text)
            except OSError as exc:
                self._lost(exc)
            except ValueError:  # the stream was closed under us
                self._lost(BrokenPipeError(errno.EPIPE, "standard output is closed"))
        return len(text)

    def flush(self) -> None:
        """Flush unless the output was lost."""
        if self.failure is None and self._inner is not None:
            try:
                self._inner.flush()
            except OSError as exc:
                self._lost(exc)
            except ValueError:
                self._lost(BrokenPipeError(errno.EPIPE, "standard output is closed"))

    def isatty(self) -> bool:
        """Whether the output is a terminal (never once it was lost)."""
        return self.failure is None and self._inner is not None and self._inner.isatty()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


def _stdout_status(command: str, out: _GuardedStdout, status: int) -> int:
    out.flush()
    if out.failure is None:
        return status
    why = out.failure.strerror or str(out.failure)
    with contextlib.suppress(OSError, ValueError):
        print(
            f"creep {command}: error: output lost ({why}); the command ran to its end",
            file=sys.stderr,
        )
    code = 141 if isinstance(out.failure, BrokenPipeError) else 1
    return code if status == 0 else status


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``creep``; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    saved = sys.stdout
    out = _GuardedStdout(saved)
    sys.stdout = out
    try:
        status: int = args.handler(args)
    except KeyboardInterrupt:
        print("creep: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if os.environ.get("CREEP_TRACEBACK"):
            raise
        message = " ".join(str(exc).split()) or type(exc).__name__
        from creep_env.extras import MissingExtra  # here: the CLI starts without gymnasium

        known = CommandError | ValueError | OSError | MissingExtra
        kind = "" if isinstance(exc, known) else "internal error: "
        print(f"creep {args.command}: error: {kind}{message}", file=sys.stderr)
        return 2
    finally:
        sys.stdout = saved
    return _stdout_status(args.command, out, status)
