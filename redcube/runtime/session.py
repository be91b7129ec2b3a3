"""One run of a spec, as `redcube run` makes it: interpreter, plant, trace and report together."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from redcube import __version__
from redcube.errors import Diagnostic, Location, SpecError
from redcube.runtime.engine import Interpreter, Plant, RunOutcome
from redcube.runtime.trace import TraceWriter
from redcube.runtime.values import to_json
from redcube.spec import ir

DEFAULT_DURATION_S = 10.0
"""How long a spec without a plant runs when no --duration is given."""


@dataclass
class RunOptions:
    seed: int | None = None
    duration_s: float | None = None
    scenario: Path | None = None
    trace: Path | None = None
    report: Path | None = None
    video: Path | None = None
    gui: bool = False
    check_contracts: bool = False


@dataclass
class RunResult:
    outcome: RunOutcome
    report: dict[str, Any]


def writable(path: Path | None, what: str) -> None:
    """Refuse, before anything runs, an output path whose folder does not exist."""
    if path is None:
        return
    parent = path.resolve().parent
    if not parent.is_dir():
        raise SpecError(
            [
                Diagnostic(
                    Location(str(path)), f"cannot write the {what}: folder {parent} does not exist"
                )
            ]
        )
    if path.is_dir():
        raise SpecError(
            [Diagnostic(Location(str(path)), f"cannot write the {what}: it is a folder")]
        )


def needs_display(options: RunOptions) -> None:
    """PyBullet's window needs an X display on Linux; without one it would end the process."""
    import os
    import sys

    if (
        options.gui
        and sys.platform.startswith("linux")
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    ):
        raise SpecError(
            [
                Diagnostic(
                    Location("--gui"),
                    "--gui needs a display, and none is set (DISPLAY)",
                    hint="run without --gui, or under a display server such as Xvfb",
                )
            ]
        )


def make_plant(system: ir.System, options: RunOptions) -> tuple[Plant | None, int]:
    """The spec's plant and the seed it runs with (the plant decides its default seed)."""
    if system.plant is None:
        return None, 0 if options.seed is None else options.seed
    needs_display(options)
    if system.plant.model != "conveyor_cell":
        raise SpecError(
            [
                Diagnostic(
                    Location(system.file),
                    f"unknown plant model '{system.plant.model}'",
                    hint="the available plant is: conveyor_cell",
                )
            ]
        )
    from redcube.runtime.plants import make_conveyor_cell

    return make_conveyor_cell(system, options)


def run_system(
    system: ir.System,
    options: RunOptions,
    progress: Callable[[int, Interpreter], None] | None = None,
) -> RunResult:
    """Run a checked System; bad options are SpecError before anything runs."""
    for path, what in (
        (options.trace, "trace"),
        (options.report, "report"),
        (options.video, "video"),
    ):
        writable(path, what)
    plant, seed = make_plant(system, options)
    trace = None
    try:
        if options.trace is not None:
            trace = TraceWriter(
                options.trace,
                header={
                    "spec": system.file,
                    "seed": seed,
                    "redcube": __version__,
                    "base_step_ms": system.base_step_ms,
                    "subsystems": {s.name: s.period_ms for s in system.subsystems()},
                },
            )
        interp = Interpreter(
            system, plant=plant, trace=trace, check_contracts=options.check_contracts
        )
        duration_ms = None
        if options.duration_s is not None:
            duration_ms = int(round(options.duration_s * 1000))
        elif plant is None:
            duration_ms = int(DEFAULT_DURATION_S * 1000)
        else:
            duration_ms = getattr(plant, "cap_ms", None)
        start = time.perf_counter()
        callback = (lambda t_ms: progress(t_ms, interp)) if progress is not None else None
        outcome = interp.run(duration_ms, progress=callback)
        wall = time.perf_counter() - start
        report = build_report(system, interp, outcome, wall, seed, plant)
    finally:
        if trace is not None:
            trace.close()
        if plant is not None and hasattr(plant, "close"):
            plant.close()
    if options.report is not None:
        options.report.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    return RunResult(outcome, report)


def build_report(
    system: ir.System,
    interp: Interpreter,
    outcome: RunOutcome,
    wall_s: float,
    seed: int,
    plant: Plant | None,
) -> dict[str, Any]:
    sim_s = interp.t_ms / 1000.0
    report: dict[str, Any] = {
        "spec": system.file,
        "seed": seed,
        "outcome": outcome.reason,
        "message": outcome.message,
        "sim_time_s": round(sim_s, 3),
        "wall_time_s": round(wall_s, 3),
        "real_time_factor": round(sim_s / wall_s, 3) if wall_s > 0 else None,
        "subsystems": interp.timing(),
        "behaviours": {
            name: {"selected": r.selections, "steps": r.behaviour_steps}
            for name, r in interp.runners.items()
        },
        "final_memory": {
            name: to_json({k: v for k, v in r.memory.items()}) for name, r in interp.runners.items()
        },
    }
    if plant is not None and hasattr(plant, "summary"):
        report.update(plant.summary())
    return report


__all__ = ["RunOptions", "RunResult", "run_system"]
