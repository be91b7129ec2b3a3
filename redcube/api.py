"""redcube's public API: check a spec, load it, run it, read what happened.

Everything a program needs to use redcube as a library is importable from here; every other
module is private by convention and may change between versions. `docs/api.md` shows it in
use.

    from redcube import api

    result = api.validate("specs/agent_a1.yaml")       # never raises for a bad spec
    system = api.load("specs/agent_a1.yaml")           # SpecError when the spec is invalid
    run = api.run(system, seed=3, duration_s=5.0)      # always ends with its report
    print(run.report["outcome"], run.report["plant"]["targets_binned"])

    with api.start(system, seed=3) as live:             # a run made piece by piece
        live.run_until(2.0)
        snapshot = live.snapshot()                     # its whole state at 2 s
        live.run_until(4.0)
        live.restore(snapshot)                         # back at 2 s: it goes on as before

Writing a plant or a block library: subclass `Plant` and declare its devices with
`effector`, `receptor` and `channel`; decorate a block function with `transition_block`.
"""

from __future__ import annotations

from pathlib import Path

from redcube.blocks import transition_block
from redcube.errors import Diagnostic, Location, RedcubeError, RunError, SnapshotError, SpecError
from redcube.plants.base import (
    DeviceDecl,
    Plant,
    PlantRequest,
    Problem,
    SpecDevice,
    channel,
    effector,
    receptor,
)
from redcube.runtime.engine import RunOutcome, RunSnapshot
from redcube.runtime.session import LiveRun, RunOptions, RunResult, run_system
from redcube.spec.ir import System
from redcube.spec.load import CheckResult, check_spec, load_spec

__all__ = [
    "CheckResult",
    "DeviceDecl",
    "Diagnostic",
    "LiveRun",
    "Location",
    "Plant",
    "PlantRequest",
    "Problem",
    "RedcubeError",
    "RunError",
    "RunOptions",
    "RunOutcome",
    "RunResult",
    "RunSnapshot",
    "SnapshotError",
    "SpecDevice",
    "SpecError",
    "System",
    "channel",
    "effector",
    "load",
    "receptor",
    "run",
    "start",
    "transition_block",
    "validate",
]


def validate(path: str | Path) -> CheckResult:
    """Check a spec file as `redcube validate` does, running none of its code.

    Every mistake in the spec is a `Diagnostic` in the result (`result.ok`,
    `result.errors`, `result.warnings`, `result.diagnostics`); `result.system` is the
    checked `System` (partial when there are errors, None when the file did not parse).
    """
    return check_spec(path)


def load(path: str | Path) -> System:
    """The checked `System` of a valid spec, with its blocks and plant imported to run.

    Raises `SpecError` (its `diagnostics` say what and where) when the spec is invalid.
    Unlike `validate`, this imports the spec's block and plant files beside it.
    """
    return load_spec(path)


def run(
    system: System,
    *,
    seed: int | None = None,
    duration_s: float | None = None,
    scenario: str | Path | None = None,
    trace: str | Path | None = None,
    report: str | Path | None = None,
    video: str | Path | None = None,
) -> RunResult:
    """Run a loaded `System` against its plant, as `redcube run` does.

    `seed` drives all randomness of the run (None: the scenario's seed); `duration_s`
    caps the simulated time (None: the plant's own duration); `scenario` replaces the
    spec's scenario file; `trace`, `report` and `video` are files to write. Options the
    run cannot honour raise `SpecError` before anything runs; from then on the run always
    ends with its report: `result.outcome.reason` is "duration", "finished",
    "interrupted" or "error" (with `result.outcome.message`), and `result.report` is the
    same dictionary `--report` writes.
    """

    def path(value: str | Path | None) -> Path | None:
        return None if value is None else Path(value)

    options = RunOptions(
        seed=seed,
        duration_s=duration_s,
        scenario=path(scenario),
        trace=path(trace),
        report=path(report),
        video=path(video),
    )
    return run_system(system, options)


def start(
    system: System,
    *,
    seed: int | None = None,
    scenario: str | Path | None = None,
    trace: str | Path | None = None,
    report: str | Path | None = None,
) -> LiveRun:
    """Start a run of a loaded `System` to make piece by piece: `run_until(t_s)` makes the
    ticks before simulated time `t_s`, `snapshot()` takes the run's whole state (every
    subsystem's memory, buffers, freshness, active behaviour and steps, the scheduler's
    clock, the plant's world and its random generators), `restore(snapshot, trace=...)`
    puts the run back there, and `close()` ends it and gives its `RunResult` (also on
    leaving a `with` block).

    Options are those of `run`, checked the same way (`SpecError` before anything runs).
    A plant that cannot snapshot its world (`Plant.supports_snapshot` false, e.g. the
    conveyor cell) makes `snapshot` raise `SnapshotError`; the run itself goes on.
    """

    def path(value: str | Path | None) -> Path | None:
        return None if value is None else Path(value)

    options = RunOptions(seed=seed, scenario=path(scenario), trace=path(trace), report=path(report))
    return LiveRun(system, options)
