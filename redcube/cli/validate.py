"""`redcube validate SPEC...` and `redcube schema`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from redcube.cli.common import EXIT_INVALID, EXIT_OK, out, print_diagnostics
from redcube.expr.limits import DEFAULT_TIMEOUT_S


def validate(
    specs: Annotated[list[Path], typer.Argument(help="Spec files to check.", metavar="SPEC...")],
    quiet: Annotated[
        bool,
        typer.Option(
            "--quiet", "-q", help="Print only problems and each spec's verdict, not the facts."
        ),
    ] = False,
    proof_timeout: Annotated[
        float,
        typer.Option(
            "--proof-timeout",
            min=0.01,
            max=3600,
            metavar="SECONDS",
            help="Time limit of the solver for each subsystem's proofs.",
        ),
    ] = DEFAULT_TIMEOUT_S,
) -> None:
    """Check specs and prove what can be proved; exit 1 if any spec is invalid."""
    from redcube.expr.proofs import time_limit
    from redcube.spec.check import buffer_line, inter_agent_buffers
    from redcube.spec.load import check_spec

    code = EXIT_OK
    for path in specs:
        with time_limit(proof_timeout):
            result = check_spec(path)
        print_diagnostics(result.diagnostics)
        n_err, n_warn = len(result.errors), len(result.warnings)
        if not result.ok:
            code = EXIT_INVALID
            out.print(
                f"{path}: invalid ({_count(n_err, 'error')}, {_count(n_warn, 'warning')})",
                markup=False,
            )
            continue
        system = result.system
        assert system is not None
        subs = system.subsystems()
        behaviours = sum(len(s.behaviours) for s in subs)
        blocks = sum(
            len(t.blocks) for s in subs for b in s.behaviours.values() for t in b.transitions
        )
        counts = [
            _count(len(system.agents), "agent"),
            _count(len(subs), "subsystem"),
            _count(behaviours, "behaviour"),
            _count(blocks, "block"),
        ]
        if n_warn:
            counts.append(_count(n_warn, "warning"))
        out.print(f"{path}: valid: {', '.join(counts)}", markup=False)
        if not quiet:
            links = inter_agent_buffers(system)
            if links:
                out.print(f"  inter-agent buffers ({len(links)}):", markup=False)
                for sub, buf in links:
                    out.print(f"    {buffer_line(sub, buf)}", markup=False)
            for fact in system.facts:
                out.print(f"  {fact}", markup=False)
    raise typer.Exit(code)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'s' * (n != 1)}"


def schema() -> None:
    """Print the JSON Schema of the spec format (for editor completion and checking)."""
    from redcube.spec.templates import source_schema

    data = source_schema()
    data["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    data["title"] = "redcube spec, version 1"
    out.print(json.dumps(data, indent=2), markup=False)
