"""`redcube run SPEC`: execute a spec and report what happened."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from redcube.cli.common import EXIT_INVALID, EXIT_OK, err, is_terminal, out, print_diagnostics
from redcube.errors import SpecError
from redcube.runtime.engine import Interpreter
from redcube.runtime.session import RunOptions, run_system
from redcube.spec.load import check_spec


def run(
    spec: Annotated[Path, typer.Argument(help="The spec to run.")],
    scenario: Annotated[
        Path | None, typer.Option("--scenario", help="Scenario file (default: the spec's).")
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", help="Seed of the run's one random generator.")
    ] = None,
    duration: Annotated[
        float | None, typer.Option("--duration", min=0.001, help="Simulated seconds to run.")
    ] = None,
    report: Annotated[
        Path | None, typer.Option("--report", help="Write the JSON report here.")
    ] = None,
    trace: Annotated[
        Path | None, typer.Option("--trace", help="Write the JSON Lines trace here.")
    ] = None,
    video: Annotated[
        Path | None, typer.Option("--video", help="Write an MP4 of the camera and a side view.")
    ] = None,
    gui: Annotated[
        bool, typer.Option("--gui", help="Show the PyBullet window (needs a display).")
    ] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="No progress bar and no summary.")
    ] = False,
    debug: Annotated[
        bool, typer.Option("--debug", help="Check every block's results against its contract.")
    ] = False,
) -> None:
    """Execute SPEC with the multi-rate interpreter (against its plant, if it has one)."""
    result = check_spec(spec, load_code=True)
    if not result.ok or result.system is None:
        print_diagnostics(result.diagnostics)
        err.print(f"{spec}: invalid spec, nothing was run", markup=False)
        raise typer.Exit(EXIT_INVALID)
    options = RunOptions(
        seed=seed,
        duration_s=duration,
        scenario=scenario,
        trace=trace,
        report=report,
        video=video,
        gui=gui,
        check_contracts=debug,
    )
    show = not quiet and is_terminal()
    try:
        if show:
            with Progress(
                TextColumn("[bold]{task.description}"),
                BarColumn(),
                TextColumn("{task.fields[info]}"),
                TimeElapsedColumn(),
                transient=True,
            ) as bar:
                task = bar.add_task("running", total=None, info="")

                def progress(t_ms: int, interp: Interpreter) -> None:
                    extra = interp.plant.progress_text() if interp.plant is not None else ""
                    bar.update(
                        task, info=f"t = {t_ms / 1000:.1f} s" + (f"  {extra}" if extra else "")
                    )

                outcome = run_system(result.system, options, progress)
        else:
            outcome = run_system(result.system, options)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        err.print(f"{spec}: nothing was run", markup=False)
        raise typer.Exit(EXIT_INVALID) from None
    if not quiet:
        print_summary(outcome.report)
    kept = [
        f"{what} kept in {p}" for what, p in (("trace", trace), ("report", report)) if p is not None
    ]
    if outcome.outcome.reason == "interrupted":
        err.print("run interrupted" + (": " + ", ".join(kept) if kept else ""), markup=False)
        raise typer.Exit(130)
    if outcome.outcome.reason == "error":
        err.print(f"error: the run stopped: {outcome.outcome.message}", markup=False)
        if kept:
            err.print(", ".join(kept), markup=False)
        raise typer.Exit(EXIT_INVALID)
    raise typer.Exit(EXIT_OK)


def print_summary(report: dict) -> None:
    out.print(
        f"ran {report['spec']}: {report['sim_time_s']:.3f} s simulated "
        f"in {report['wall_time_s']:.2f} s "
        f"(real-time factor {report['real_time_factor']}), stopped by {report['outcome']}",
        markup=False,
    )
    plant = report.get("plant", {})
    if "targets_spawned" in plant:
        out.print(
            f"red cubes: {plant['targets_binned']} of {plant['targets_spawned']} binned, "
            f"{plant['targets_missed']} missed, {plant['targets_dropped']} dropped; "
            f"other cubes binned: {plant['non_targets_binned']} "
            f"of {plant['non_targets_spawned']}",
            markup=False,
        )
    table = Table(title=None, show_edge=False)
    for col in (
        "subsystem",
        "period",
        "steps",
        "p50 ms",
        "p99 ms",
        "max ms",
        "overruns",
        "behaviours (selected)",
    ):
        table.add_column(col)
    for name, t in report["subsystems"].items():
        picks = report["behaviours"][name]["selected"]
        table.add_row(
            name,
            f"{t['period_ms']} ms",
            str(t["steps"]),
            f"{t['compute_ms']['p50']:.3f}",
            f"{t['compute_ms']['p99']:.3f}",
            f"{t['compute_ms']['max']:.3f}",
            str(t["overruns"]),
            ", ".join(f"{b} {n}" for b, n in picks.items()),
        )
    out.print(table)
