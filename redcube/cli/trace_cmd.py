"""`redcube trace summary FILE` and `redcube trace plot FILE`: reading a run's trace."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from redcube.cli.common import EXIT_INVALID, fail, guarded, out, print_diagnostics
from redcube.errors import SpecError

app = typer.Typer(help="Read run traces: timelines, totals and plots.", no_args_is_help=True)


@app.command("summary")
@guarded
def summary(
    trace: Annotated[Path, typer.Argument(help="A trace written by `redcube run --trace`.")],
    segments: Annotated[
        int,
        typer.Option(
            "--segments", min=0, help="Timeline spans to list per subsystem (0: all of them)."
        ),
    ] = 12,
) -> None:
    """Each subsystem's behaviour timeline and, per behaviour, its time and entries."""
    from redcube.runtime.trace import read_trace
    from redcube.view.timeline import summary_lines

    try:
        data = read_trace(trace)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    for line in summary_lines(data, segments):
        out.print(line, markup=False)


@app.command("plot")
@guarded
def plot(
    trace: Annotated[Path, typer.Argument(help="A trace written by `redcube run --trace`.")],
    fields: Annotated[
        list[str] | None,
        typer.Option(
            "--field",
            "-f",
            help="A field to plot: SUBSYSTEM.memory.NAME or SUBSYSTEM.BUFFER.FIELD, with an "
            "optional component (.z, .yaw, .0); several joined by commas share a panel. "
            "Repeat for more panels. Default: the reference agent's tip height, tracked cube "
            "position, gripper opening and STATUS (another spec: its memory fields that change).",
        ),
    ] = None,
    out_file: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="The image to write (.png, .svg or .pdf); default: the trace's name with .png.",
        ),
    ] = None,
) -> None:
    """Plot fields of a trace over simulated time, with each subsystem's behaviours."""
    from redcube.view.plot import FORMATS, figure, save
    from redcube.view.series import Panel, parse_ref, read_fields

    target = out_file if out_file is not None else trace.with_suffix(".png")
    if target.suffix.lower().lstrip(".") not in FORMATS:
        raise fail(
            f"{target}: cannot write a plot as '{target.suffix or 'no suffix'}'; "
            f"name a .png, .svg or .pdf file"
        )
    try:  # a missing folder is made, as `redcube run` and `redcube docs` make theirs
        target.resolve().parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise fail(f"{target}: cannot write the plot: {exc.strerror or exc}") from None
    try:
        panels = (
            [Panel(tuple(parse_ref(p) for p in f.split(",") if p.strip())) for f in fields]
            if fields
            else None
        )
        data, drawn = read_fields(trace, panels)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    if not drawn:
        raise fail(
            f"{trace}: no field to plot (nothing in the trace changes); name one with --field"
        )
    save(figure(data, drawn), target)
    names = ", ".join(str(r) for panel, _ in drawn for r in panel.refs)
    out.print(f"wrote {target}: {names}", markup=False)
