"""`redcube trace summary FILE`: behaviour timelines and counts of a run's trace."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from redcube.cli.common import EXIT_INVALID, guarded, out, print_diagnostics
from redcube.errors import SpecError
from redcube.runtime.trace import read_trace

app = typer.Typer(help="Read run traces.", no_args_is_help=True)


@app.command("summary")
@guarded
def summary(
    trace: Annotated[Path, typer.Argument(help="A trace written by `redcube run --trace`.")],
    segments: Annotated[
        int, typer.Option("--segments", min=0, help="Timeline segments to show per subsystem.")
    ] = 12,
) -> None:
    """Print each subsystem's behaviour timeline and how often each behaviour ran."""
    try:
        data = read_trace(trace)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    header, end = data.header, data.end
    out.print(
        f"trace of {header.get('spec')} (seed {header.get('seed')}), "
        + (
            f"ended at t = {end['t_ms'] / 1000:.3f} s by {end['reason']}"
            if end
            else "cut short (no end record)"
        ),
        markup=False,
    )
    if end and end.get("message"):
        out.print(f"  {end['message']}", markup=False)
    counts = Table(show_edge=False)
    for col in ("subsystem", "steps", "behaviour", "selected", "steps in it"):
        counts.add_column(col)
    for sub in sorted(data.timelines):
        per_steps: dict[str, int] = {}
        for seg in data.timelines[sub]:
            per_steps[seg.behaviour] = per_steps.get(seg.behaviour, 0) + seg.steps
        for i, (behaviour, n) in enumerate(sorted(data.selections[sub].items())):
            counts.add_row(
                sub if i == 0 else "",
                str(data.steps[sub]) if i == 0 else "",
                behaviour,
                str(n),
                str(per_steps.get(behaviour, 0)),
            )
    out.print(counts)
    for sub in sorted(data.timelines):
        timeline = data.timelines[sub]
        shown = timeline[:segments]
        text = "  ".join(f"{s.behaviour}[{s.start_ms}–{s.end_ms} ms]" for s in shown)
        more = f"  … {len(timeline) - len(shown)} more" if len(timeline) > len(shown) else ""
        out.print(f"{sub}: {text}{more}", markup=False)
