"""`redcube docs SPEC`: the formal description of a spec, in Markdown or LaTeX."""

from __future__ import annotations

import os
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from redcube.cli.common import (
    EXIT_INVALID,
    fail,
    finish_export,
    out,
    print_diagnostics,
)


class DocFormat(StrEnum):
    md = "md"
    latex = "latex"


OUTPUT_HELP = "Write here (figures go to NAME_figures/ beside it); default: print the text."


def docs(
    spec: Annotated[Path, typer.Argument(help="The spec file to describe.", metavar="SPEC")],
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help=OUTPUT_HELP, metavar="FILE")
    ] = None,
    fmt: Annotated[
        DocFormat,
        typer.Option("--format", help="md (Markdown with LaTeX math) or latex (a whole document)."),
    ] = DocFormat.md,
) -> None:
    """Write the formal description: structure, memory and buffers, FSMs, conditions,
    transition functions with their DFDs, and the time steps.

    A spec with errors is described as far as it checked, after its errors; exit 1.
    """
    from redcube.export.diagrams import ExportError
    from redcube.export.docs import write_docs
    from redcube.spec.load import check_spec

    result = check_spec(spec)
    if result.system is None:
        print_diagnostics(result.diagnostics)
        raise typer.Exit(EXIT_INVALID)
    try:
        written = write_docs(result.system, result.diagnostics, spec, output, fmt.value)
    except ExportError as exc:
        print_diagnostics(result.diagnostics)
        raise fail(str(exc)) from None
    if output is None:
        out.print(written.text, markup=False, end="")
    else:
        out.print(str(output), markup=False)
        figures = [p for p in written.paths if p != output]
        if figures:
            out.print(f"{figures[0].parent}{os.sep} ({len(figures)} figure files)", markup=False)
    raise finish_export(result, spec, written.warnings, "the description covers")
