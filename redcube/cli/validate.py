"""`redcube validate SPEC...` and `redcube schema`."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from redcube.cli.common import EXIT_INVALID, EXIT_OK, out, print_diagnostics
from redcube.spec.load import check_spec
from redcube.spec.model import SpecModel


def validate(
    specs: list[Path] = typer.Argument(..., help="Spec files to check.", metavar="SPEC..."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print only problems."),
) -> None:
    """Check specs and prove what can be proved; exit 1 if any spec is invalid."""
    code = EXIT_OK
    for path in specs:
        result = check_spec(path)
        print_diagnostics(result.diagnostics)
        n_err, n_warn = len(result.errors), len(result.warnings)
        if not result.ok:
            code = EXIT_INVALID
            out.print(f"{path}: invalid ({n_err} error{'s' * (n_err != 1)}, "
                      f"{n_warn} warning{'s' * (n_warn != 1)})", markup=False)
            continue
        system = result.system
        assert system is not None
        subs = system.subsystems()
        behaviours = sum(len(s.behaviours) for s in subs)
        blocks = sum(len(t.blocks) for s in subs for b in s.behaviours.values() for t in b.transitions)
        out.print(f"{path}: valid: {len(system.agents)} agent{'s' * (len(system.agents) != 1)}, "
                  f"{len(subs)} subsystems, {behaviours} behaviours, {blocks} blocks"
                  + (f", {n_warn} warning{'s' * (n_warn != 1)}" if n_warn else ""), markup=False)
        if not quiet:
            for fact in system.facts:
                out.print(f"  {fact}", markup=False)
    raise typer.Exit(code)


def schema() -> None:
    """Print the JSON Schema of the spec format (for editor completion and checking)."""
    data = SpecModel.model_json_schema(by_alias=True)
    data["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    data["title"] = "redcube spec, version 1"
    out.print(json.dumps(data, indent=2), markup=False)
