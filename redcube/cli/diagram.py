"""`redcube diagram SPEC`: structure, FSM and data-flow diagrams of a spec, as files."""

from __future__ import annotations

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


class View(StrEnum):
    structure = "structure"
    system = "system"
    fsm = "fsm"
    dfd = "dfd"
    all = "all"


class Format(StrEnum):
    dot = "dot"
    mermaid = "mermaid"
    svg = "svg"
    png = "png"


FORMAT_HELP = "dot and mermaid are text; svg and png need Graphviz's dot program."


def diagram(
    spec: Annotated[Path, typer.Argument(help="The spec file to draw.", metavar="SPEC")],
    view: Annotated[View, typer.Option("--view", help="Which diagrams.")] = View.all,
    fmt: Annotated[Format, typer.Option("--format", "-f", help=FORMAT_HELP)] = Format.dot,
    out_dir: Annotated[
        Path, typer.Option("--out", "-o", help="Folder to write into.", metavar="DIR")
    ] = Path("diagrams"),
) -> None:
    """Write one diagram file per view and subsystem/behaviour; print their paths.

    A spec with errors still gives the diagrams of its valid parts, then its errors and exit 1.
    """
    from redcube.export.diagrams import VIEWS, ExportError, diagrams, write_diagrams
    from redcube.spec.load import check_spec

    result = check_spec(spec)
    if result.system is None:
        print_diagnostics(result.diagnostics)
        raise typer.Exit(EXIT_INVALID)
    views = VIEWS if view is View.all else (view.value,)
    try:
        written = write_diagrams(diagrams(result.system, views), out_dir, fmt.value)
    except ExportError as exc:
        print_diagnostics(result.diagnostics)
        raise fail(str(exc)) from None
    for path in written.paths:
        out.print(str(path), markup=False)
    warnings = list(written.warnings)
    if view is View.system and len(result.system.agents) < 2:
        warnings.append("the system view is drawn only for a system of several agents; this "
                        "one has one (its structure view shows it: --view structure)")
    raise finish_export(result, spec, warnings, "the diagrams show")
