"""What every command shares: printing diagnostics the same way, exit codes."""

from __future__ import annotations

import functools
import os
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import typer
from rich.console import Console

from redcube.errors import Diagnostic, render_all

EXIT_OK = 0
EXIT_INVALID = 1
EXIT_USAGE = 2

class OutputClosed(Exception):
    """Whoever read the command's output stopped reading (`redcube ... | head -1`)."""


def _stop_writing() -> None:
    # Point stdout at /dev/null so that nothing (not even Python's final flush) writes into
    # the closed pipe again, then stop: the reader wanted no more.
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


class _Console(Console):
    def on_broken_pipe(self) -> None:
        # rich's own reaction is sys.exit(1), which would read as someone's stray exit
        _stop_writing()
        raise OutputClosed


out = _Console(highlight=False, soft_wrap=True, emoji=False)
err = _Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)


def print_diagnostics(diagnostics: list[Diagnostic]) -> None:
    """Diagnostics to stderr as `file:line:col: severity: message`, excerpt and hint (each
    file read once, however many diagnostics it has)."""
    if diagnostics:
        err.print(render_all(diagnostics), markup=False)


F = TypeVar("F", bound=Callable[..., Any])


def guarded(command: F) -> F:
    """The CLI's last boundary: whatever a command meets that no inner boundary turned into
    a diagnostic — a file system refusing a path, input too deep to process, a stray
    sys.exit(), a bug — ends with one line on stderr and exit 1, never a traceback. Ctrl-C
    and the command's own exit pass through; output read by something that stops reading
    (`| head -1`) ends the command quietly, with exit 1."""

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except (typer.Exit, typer.Abort, KeyboardInterrupt):
            raise
        except (OutputClosed, BrokenPipeError):  # the reader went away: stop, say nothing
            _stop_writing()
        except SystemExit as exc:  # someone's sys.exit(), not the command's own exit
            err.print(f"error: the command was ended by sys.exit({exc.code})", markup=False)
        except OSError as exc:
            where = f": {str(exc.filename)[:200]}" if exc.filename else ""
            err.print(f"error: {exc.strerror or exc}{where}", markup=False)
        except (RecursionError, MemoryError) as exc:
            err.print(f"error: the input is too large or too deeply nested ({type(exc).__name__})")
        except Exception as exc:
            err.print(
                f"error: internal error (a bug in redcube, please report it): "
                f"{type(exc).__name__}: {exc}",
                markup=False,
            )
        raise typer.Exit(EXIT_INVALID)

    return run  # type: ignore[return-value]


def fail(message: str, code: int = EXIT_INVALID) -> typer.Exit:
    err.print(f"error: {message}", markup=False)
    return typer.Exit(code)


def is_terminal() -> bool:
    return sys.stdout.isatty()


def finish_export(result: Any, spec: object, warnings: list[str], covered: str) -> typer.Exit:
    """End an export command: warnings, the spec's diagnostics, exit 1 when it is invalid.

    `covered` completes "…; the diagrams show / the description covers the parts that are
    valid", since an invalid spec still gets what can be drawn of it.
    """
    for warning in warnings:
        err.print(f"warning: {warning}", markup=False)
    print_diagnostics(result.diagnostics)
    if not result.ok:
        n = len(result.errors)
        err.print(
            f"{spec}: invalid ({n} error{'s' * (n != 1)}); {covered} the parts that are valid",
            markup=False,
        )
        return typer.Exit(EXIT_INVALID)
    return typer.Exit(EXIT_OK)
