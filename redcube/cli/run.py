"""`redcube run SPEC`: execute a spec and report what happened."""

from __future__ import annotations

import textwrap
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import (
    BarColumn,
    Progress,
    TaskProgressColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from redcube.cli.common import EXIT_INVALID, EXIT_OK, err, out, print_diagnostics
from redcube.errors import SpecError
from redcube.view.text import table

if TYPE_CHECKING:
    from redcube.runtime.engine import Interpreter
    from redcube.runtime.session import RunOptions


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
        Path | None,
        typer.Option(
            "--video",
            help="Write an MP4: the camera with what its receptor reported, a side view, "
            "the time, each subsystem's behaviour and the score.",
        ),
    ] = None,
    rerun: Annotated[
        Path | None,
        typer.Option(
            "--rerun",
            help="Write a Rerun recording (.rrd) of the run: camera, detections, poses, "
            "behaviours and fields on one timeline (needs the rerun extra).",
        ),
    ] = None,
    rerun_fields: Annotated[
        list[str] | None,
        typer.Option(
            "--rerun-field",
            help="A field the recording plots (as in `redcube trace plot --field`); repeat "
            "for more. Default: the reference agent's set, or every memory field.",
        ),
    ] = None,
    gui: Annotated[
        bool, typer.Option("--gui", help="Show the PyBullet window (needs a display).")
    ] = False,
    quiet: Annotated[
        bool,
        typer.Option("--quiet", "-q", help="No progress, no summary, no list of what was written."),
    ] = False,
    debug: Annotated[
        bool, typer.Option("--debug", help="Check every block's results against its contract.")
    ] = False,
) -> None:
    """Execute SPEC with the multi-rate interpreter (against its plant, if it has one)."""
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import check_spec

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
        rerun=rerun,
        rerun_fields=tuple(rerun_fields or ()),
        gui=gui,
        check_contracts=debug,
    )
    try:
        with progress_for(quiet) as progress:
            outcome = run_system(result.system, options, progress)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        err.print(f"{spec}: nothing was run", markup=False)
        raise typer.Exit(EXIT_INVALID) from None
    if not quiet:
        print_summary(outcome.report)
    written = written_files(options)
    kept = ", ".join(f"{what} kept in {path}" for what, path in written)
    if outcome.outcome.reason == "interrupted":
        err.print("run interrupted" + (": " + kept if kept else ""), markup=False)
        raise typer.Exit(130)
    if outcome.outcome.reason == "error":
        err.print(f"error: the run stopped: {outcome.outcome.message}", markup=False)
        if kept:
            err.print(kept, markup=False)
        raise typer.Exit(EXIT_INVALID)
    if written and not quiet:
        out.print("wrote " + ", ".join(f"{what} {path}" for what, path in written), markup=False)
    raise typer.Exit(EXIT_OK)


def written_files(options: RunOptions) -> list[tuple[str, Path]]:
    """(what, path) of every output of the run that exists: report, trace, video, …"""
    outputs = (
        ("report", options.report),
        ("trace", options.trace),
        ("video", options.video),
        ("Rerun recording", options.rerun),
    )
    return [(what, path) for what, path in outputs if path is not None and path.exists()]


@contextmanager
def progress_for(quiet: bool) -> Iterator[Callable[[int, Interpreter], None] | None]:
    """The run's progress: a bar on a terminal, a line every PROGRESS_EVERY_S of wall time
    elsewhere (a CI log, a file), nothing when quiet. On stderr: stdout keeps the summary."""
    if quiet:
        yield None
    elif err.is_terminal:
        with ProgressBar() as bar:
            yield bar
    else:
        yield ProgressLines(err.print)


def _total(interp: Interpreter) -> int | None:
    return interp.duration_ms if interp.duration_ms and interp.duration_ms > 0 else None


def _plant_text(interp: Interpreter) -> str:
    try:
        return interp.plant.progress_text() if interp.plant is not None else ""
    except Exception:  # a plant's words for the bar are not worth stopping the run
        return ""


class ProgressBar:
    """On a terminal: percentage of the simulated duration, times, an estimate of the rest."""

    def __init__(self) -> None:
        self.bar = Progress(
            TextColumn("[bold]running"),
            BarColumn(),
            TaskProgressColumn(),
            TextColumn("{task.fields[info]}"),
            TimeElapsedColumn(),
            TextColumn("elapsed, about"),
            TimeRemainingColumn(),
            TextColumn("left"),
            console=err,
            transient=True,
        )
        self.task = self.bar.add_task("running", total=None, info="")

    def __enter__(self) -> ProgressBar:
        self.bar.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.bar.__exit__(*exc)

    def __call__(self, t_ms: int, interp: Interpreter) -> None:
        total = _total(interp)
        extra = _plant_text(interp)
        info = f"t = {t_ms / 1000:.1f}" + (f" / {total / 1000:g} s" if total else " s")
        self.bar.update(
            self.task,
            total=total,
            completed=t_ms,
            info=info + (f"  {extra}" if extra else ""),
        )


PROGRESS_EVERY_S = 10.0
"""Off a terminal, a progress line every this many seconds of wall time."""


class ProgressLines:
    """Off a terminal: one line every `every_s` seconds of wall time, e.g.
    `t = 12.0 s of 75 s simulated (16 %), 20 s elapsed, about 1 min 45 s left; …`."""

    def __init__(
        self,
        write: Callable[..., None],
        every_s: float = PROGRESS_EVERY_S,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.write, self.every_s, self.clock = write, every_s, clock
        self.start = clock()
        self.next = self.start + every_s

    def __call__(self, t_ms: int, interp: Interpreter) -> None:
        now = self.clock()
        if now < self.next:
            return
        self.next = now + self.every_s
        elapsed = now - self.start
        total = _total(interp)
        line = f"t = {t_ms / 1000:.1f} s"
        if total:
            line += f" of {total / 1000:g} s simulated ({100 * t_ms / total:.0f} %)"
        line += f", {_duration(elapsed)} elapsed"
        if total and t_ms > 0:
            line += f", about {_duration(elapsed * (total - t_ms) / t_ms)} left"
        extra = _plant_text(interp)
        self.write(line + (f"; {extra}" if extra else ""), markup=False)


def _duration(seconds: float) -> str:
    seconds = max(0, round(seconds))
    minutes, s = divmod(seconds, 60)
    hours, m = divmod(minutes, 60)
    if hours:
        return f"{hours} h {m} min"
    return f"{m} min {s} s" if m else f"{s} s"


COMPUTE_NOTE = (
    "compute: CPU time of one step (selection, transition functions, terminal condition) on "
    "the interpreter's thread; the plant, the video and the trace are not in it. overruns: "
    "steps whose compute time exceeded the subsystem's period (on a controller this fast, the "
    "step would have missed its deadline)."
)


def fault_line(faults: dict) -> str:
    """The faults the plant injected, per kind: how many, and when (s)."""
    parts = []
    for kind, entry in faults.items():
        times = ", ".join(f"{e['t_s']:.1f}" for e in entry.get("events", []))
        parts.append(f"{kind} {entry.get('injected', 0)}" + (f" (at {times} s)" if times else ""))
    return "faults injected: " + "; ".join(parts)


def print_summary(report: dict) -> None:
    """The end of a run: times and outcome, the plant's score, each subsystem's steps,
    compute times, overruns and behaviours."""
    factor = report.get("real_time_factor")
    out.print(
        f"ran {report['spec']}: {report['sim_time_s']:.3f} s simulated "
        f"in {report['wall_time_s']:.2f} s "
        + (f"(real-time factor {factor:.3g}), " if isinstance(factor, (int, float)) else "")
        + f"stopped by {report['outcome']}",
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
    faults = plant.get("faults")
    if faults:
        out.print(fault_line(faults), markup=False)
    heads = (
        "subsystem",
        "period",
        "steps",
        "compute p50 ms",
        "p99 ms",
        "max ms",
        "overruns",
        "behaviours (times selected)",
    )
    rows = []
    for name, t in report["subsystems"].items():
        picks = report["behaviours"][name]["selected"]
        rows.append(
            (
                name,
                f"{t['period_ms']} ms",
                str(t["steps"]),
                f"{t['compute_ms']['p50']:.3f}",
                f"{t['compute_ms']['p99']:.3f}",
                f"{t['compute_ms']['max']:.3f}",
                str(t["overruns"]),
                ", ".join(f"{b} {n}" for b, n in picks.items()),
            )
        )
    if rows:
        for line in table(heads, rows, right=(1, 2, 3, 4, 5, 6)):
            out.print(line, markup=False)
        for line in textwrap.wrap(COMPUTE_NOTE, 100):
            out.print(line, markup=False)
