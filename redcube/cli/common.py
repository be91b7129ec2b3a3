"""What every command shares: printing diagnostics the same way, exit codes."""

from __future__ import annotations

import sys
from typing import Any

import typer
from rich.console import Console

from redcube.errors import Diagnostic

EXIT_OK = 0
EXIT_INVALID = 1
EXIT_USAGE = 2

out = Console(highlight=False, soft_wrap=True, emoji=False)
err = Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)


def print_diagnostics(diagnostics: list[Diagnostic]) -> None:
    """Diagnostics to stderr as `file:line:col: severity: message`, excerpt and hint."""
    for d in diagnostics:
        err.print(d.render(), markup=False)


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
