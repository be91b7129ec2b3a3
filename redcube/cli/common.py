"""What every command shares: printing diagnostics the same way, exit codes."""

from __future__ import annotations

import sys

import typer
from rich.console import Console

from redcube.errors import Diagnostic

EXIT_OK = 0
EXIT_INVALID = 1
EXIT_USAGE = 2

out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)


def print_diagnostics(diagnostics: list[Diagnostic]) -> None:
    """Diagnostics to stderr as `file:line:col: severity: message`, excerpt and hint."""
    for d in diagnostics:
        err.print(d.render(), markup=False)


def fail(message: str, code: int = EXIT_INVALID) -> typer.Exit:
    err.print(f"error: {message}", markup=False)
    return typer.Exit(code)


def is_terminal() -> bool:
    return sys.stdout.isatty()
