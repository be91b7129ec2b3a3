"""One run of a spec, as `redcube run` makes it: plant, interpreter, trace and report together.

Bad input — an option the plant cannot honour, a scenario that does not check, an output
path that cannot be written — is refused with a SpecError before anything runs. From then
on every run ends with its report, whatever goes wrong: the plant failing to start, a block
or the plant raising, a value breaking its type, Ctrl-C.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from redcube import __version__
from redcube.errors import Diagnostic, Location, RunError, SnapshotError, SpecError
from redcube.plants.base import Plant, PlantRequest, Problem, spec_devices
from redcube.plants.checking import check_plant_use
from redcube.runtime.engine import Interpreter, RunOutcome, RunSnapshot
from redcube.runtime.faults import describe, internal_fault, plant_fault, source_file, user_line
from redcube.runtime.observe import Observer, RunView
from redcube.runtime.trace import TraceWriter, trace_layout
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
    rerun: Path | None = None
    """Write a Rerun recording here (redcube/view/rerun_log.py; needs the rerun extra)."""
    rerun_fields: tuple[str, ...] = ()
    """Fields the recording shows as time series (`trace plot` paths); none: the default set."""


@dataclass
class RunResult:
    outcome: RunOutcome
    report: dict[str, Any]


def _refuse(where: str, message: str, hint: str | None = None) -> SpecError:
    return SpecError([Diagnostic(Location(where), message, hint=hint)])


def writable(path: Path | None, what: str) -> None:
    """Make sure, before anything runs, that an output can be written: its folder is made
    when missing (as `redcube docs` and `diagram` do); a path that is a folder, or whose
    folder cannot be made, is refused."""
    if path is None:
        return
    try:
        is_dir = path.is_dir()
        if not is_dir:
            path.resolve().parent.mkdir(parents=True, exist_ok=True)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise _refuse(str(path)[:300], f"cannot write the {what}: {reason}") from None
    if is_dir:
        raise _refuse(str(path), f"cannot write the {what}: it is a folder")


def needs_display(options: RunOptions) -> None:
    """PyBullet's window needs an X display on Linux; without one it would end the process."""
    if (
        options.gui
        and sys.platform.startswith("linux")
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    ):
        raise _refuse(
            "--gui",
            "--gui needs a display, and none is set (DISPLAY)",
            hint="run without --gui, or under a display server such as Xvfb",
        )


def plant_request(system: ir.System, options: RunOptions) -> tuple[type[Plant], PlantRequest]:
    """The plant class and what it is started with; SpecError for options it cannot honour."""
    plant = system.plant
    assert plant is not None and plant.cls is not None, "a valid spec has a resolved plant"
    cls: type[Plant] = plant.cls
    if options.gui and not cls.supports_gui:
        raise _refuse("--gui", f"plant '{plant.model}' has no window to show")
    needs_display(options)
    if options.video is not None:
        has_images = any(
            f.vtype.kind == "image" for d in system.devices.values() for f in d.outputs.values()
        )
        if not cls.supports_video:
            raise _refuse("--video", f"plant '{plant.model}' cannot film a run")
        if not has_images:
            raise _refuse(
                "--video",
                f"plant '{plant.model}' cannot film this run: the spec has no camera "
                "(no device with an image channel)",
            )
    scenario = Path(plant.scenario) if plant.scenario else None
    if options.scenario is not None:
        if not cls.accepts_scenario:
            raise _refuse("--scenario", f"plant '{plant.model}' reads no scenario file")
        scenario = options.scenario
        try:
            found = scenario.is_file()
        except (OSError, ValueError) as exc:
            raise _refuse(str(scenario), f"scenario path is not usable: {exc}") from None
        if not found:
            raise _refuse(str(scenario), "scenario file not found")
    request = PlantRequest(
        params=plant.params,
        devices=spec_devices(system.devices),
        scenario=scenario,
        seed=options.seed,
        gui=options.gui,
        video=options.video,
        base_step_ms=system.base_step_ms,
        spec_file=system.file,
    )
    # Again, with the plant's own code (validate reads a plant beside the spec from its
    # source) and the scenario this run reads.
    problems = check_plant_use(cls, plant.model, request)
    if problems:
        raise SpecError([_diagnostic(system, p) for p in problems])
    return cls, request


def _diagnostic(system: ir.System, problem: Problem | Diagnostic) -> Diagnostic:
    """A plant's problem located in the spec (read again: the System keeps no positions),
    its instances expanded as validate reads it: a device an instance declares is located
    at the template's device, the instance named."""
    if isinstance(problem, Diagnostic):
        return problem
    from redcube.spec.source import load_yaml
    from redcube.spec.templates import expand, unfold

    try:
        doc = expand(load_yaml(system.file))
    except SpecError:
        return Diagnostic(Location(system.file), problem.message, hint=problem.hint)
    found = doc.diag(problem.path, problem.message, key=problem.key, hint=problem.hint)
    return unfold([found])[0]


def start_plant(cls: type[Plant], request: PlantRequest) -> Plant:
    """Construct the plant; whatever it raises becomes a RunError naming its line."""
    try:
        return cls(request)
    except (Exception, SystemExit) as exc:
        line = user_line(exc, [source_file(cls) or ""])
        raise RunError(
            f"plant {cls.__name__} failed to start: {describe(exc)}"
            + (f"\n  at {line}" if line else "")
        ) from None


def _prepare(
    system: ir.System, options: RunOptions
) -> tuple[tuple[type[Plant], PlantRequest] | None, Any]:
    """Every option checked before anything runs (SpecError when one cannot be honoured):
    the plant class and its request (None without a plant), and the fields a Rerun
    recording shows (None without one)."""
    for path, what in (
        (options.trace, "trace"),
        (options.report, "report"),
        (options.video, "video"),
        (options.rerun, "Rerun recording"),
    ):
        writable(path, what)
    if options.scenario is not None and system.plant is None:
        raise _refuse("--scenario", "the spec has no plant to read a scenario")
    if (options.gui or options.video is not None) and system.plant is None:
        raise _refuse("--gui" if options.gui else "--video", "the spec has no plant")
    started = None if system.plant is None else plant_request(system, options)
    recorded = None
    if options.rerun is not None:
        from redcube.view.rerun_log import check_request

        recorded = check_request(system, options.rerun_fields)
    return started, recorded


def run_system(
    system: ir.System,
    options: RunOptions,
    progress: Callable[[int, Interpreter], None] | None = None,
) -> RunResult:
    """Run a checked System; bad options are SpecError before anything runs, and from then
    on the run always ends with its report (written to `options.report` when given)."""
    started, recorded = _prepare(system, options)
    run = _Run(system, options, recorded)
    try:
        run.go(started, progress)
    finally:
        run.close()
    return run.result()


class LiveRun:
    """A run made piece by piece from Python (`redcube.api.start`): run it to a time, take
    a snapshot of its whole state, run on, restore the snapshot and run on again, and close
    it for its report. Options are checked and the plant started as `run_system` does."""

    def __init__(self, system: ir.System, options: RunOptions) -> None:
        started, recorded = _prepare(system, options)
        self._run = _Run(system, options, recorded)
        self._result: RunResult | None = None
        self._run.outcome = RunOutcome("duration", 0)
        try:
            self._run.start(started)
        except BaseException:
            self._run.close()
            raise
        interp = self._run.interp
        assert interp is not None
        self._interp: Interpreter = interp

    @property
    def t_s(self) -> float:
        """The simulated time reached (the next tick's time), in seconds."""
        return self._interp.t_ms / 1000.0

    @property
    def view(self) -> RunView:
        """The run as it stands: each subsystem's behaviour, memory and last writes."""
        return self._interp.view

    @property
    def outcome(self) -> RunOutcome:
        """How the last `run_until` ended."""
        return self._run.outcome

    def run_until(self, t_s: float) -> RunOutcome:
        """Make the ticks before simulated time `t_s`; the outcome is "duration" when the
        run got there, else "finished", "error" or "interrupted", as `run` says. A run that
        has stopped so goes no further until a snapshot is restored."""
        self._open()
        if self._run.outcome.reason != "duration":
            return self._run.outcome
        start = time.perf_counter()
        try:
            self._run.outcome = self._interp.run(int(round(t_s * 1000)), end_trace=False)
        finally:
            self._run.wall_s += time.perf_counter() - start
        return self._run.outcome

    def snapshot(self) -> RunSnapshot:
        """The run's whole state now: every subsystem's memory, input buffers, freshness,
        active behaviour and step count, the scheduler's clock, the statistics, and the
        plant's world with its generators. SnapshotError when the plant cannot snapshot its
        world (`Plant.supports_snapshot`)."""
        self._open()
        return self._interp.snapshot()

    def restore(self, snapshot: RunSnapshot, *, trace: str | Path | None = None) -> None:
        """Put the run back in the state of `snapshot`; it then goes on exactly as it went
        on from there. A trace being written is ended (reason `restored`); the run goes on
        into a new trace at `trace` (header included), or untraced."""
        self._open()
        ended_at = self._interp.t_ms
        self._interp.restore(snapshot)
        run = self._run
        if run.trace is not None and not run.trace.ended:
            run.trace.end(ended_at, "restored", f"restored to t = {snapshot.t_ms / 1000:.3f} s")
        run.trace = None
        if trace is not None:
            path = Path(trace)
            writable(path, "trace")
            run.trace = TraceWriter(path, header=run._header())
        self._interp.trace = run.trace
        run.outcome = RunOutcome("duration", snapshot.t_ms)

    def close(self) -> RunResult:
        """End the run: the plant's summary, the trace's end, the report (written to the
        `report` file when one was given). Closing again gives the same result."""
        if self._result is None:
            self._run.close()
            self._result = self._run.result()
        return self._result

    def _open(self) -> None:
        if self._result is not None:
            raise RunError("the run is closed")

    def __enter__(self) -> LiveRun:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _Run:
    """The parts of one run, kept so that whatever fails, the report can still be built."""

    def __init__(self, system: ir.System, options: RunOptions, recorded: Any = None) -> None:
        self.system = system
        self.options = options
        self.recorded = recorded  # the fields a Rerun recording shows, when one is written
        self.observers: list[Observer] = []
        self.plant: Plant | None = None
        self.trace: TraceWriter | None = None
        self.interp: Interpreter | None = None
        self.outcome = RunOutcome("error", 0, "the run did not start")
        self.wall_s = 0.0
        self.plant_seed = 0 if options.seed is None else options.seed
        self.plant_summary: dict[str, Any] | None = None

    def start(self, started: tuple[type[Plant], PlantRequest] | None) -> None:
        """Start the plant, open the trace and the observers, make the interpreter."""
        options, system = self.options, self.system
        if started is not None:
            self.plant = start_plant(*started)
            self.plant_seed = _plant_seed(self.plant)
        if options.trace is not None:
            self.trace = TraceWriter(options.trace, header=self._header())
        if options.rerun is not None:
            from redcube.view.rerun_log import RerunRecorder

            self.observers.append(
                RerunRecorder(options.rerun, system, self.plant, self.recorded or ())
            )
        self.interp = Interpreter(
            system,
            plant=self.plant,
            trace=self.trace,
            check_contracts=options.check_contracts,
            observers=self.observers,
        )

    def result(self) -> RunResult:
        """The report (written to `options.report` when given), once the run is closed."""
        seed = self.plant_seed if self.plant is not None else (self.options.seed or 0)
        report = rounded(
            build_report(
                self.system, self.interp, self.outcome, self.wall_s, seed, self.plant_summary
            )
        )
        if self.options.report is not None:
            self.options.report.write_text(
                json.dumps(json_safe(report), indent=2) + "\n", encoding="utf-8"
            )
        return RunResult(self.outcome, report)

    def go(
        self,
        started: tuple[type[Plant], PlantRequest] | None,
        progress: Callable[[int, Interpreter], None] | None,
    ) -> None:
        start = time.perf_counter()
        try:
            self.start(started)
            interp = self.interp
            assert interp is not None
            callback = (lambda t_ms: progress(t_ms, interp)) if progress is not None else None
            self.outcome = interp.run(self._duration_ms(), progress=callback, end_trace=False)
        except RunError as exc:
            self.outcome = RunOutcome("error", self._t_ms(), str(exc))
        except KeyboardInterrupt:
            self.outcome = RunOutcome("interrupted", self._t_ms(), "interrupted by the user")
        except Exception as exc:
            self.outcome = RunOutcome("error", self._t_ms(), internal_fault(exc))
        finally:
            self.wall_s = time.perf_counter() - start

    def _header(self) -> dict[str, Any]:
        system = self.system
        return {
            "spec": system.file,
            "seed": self.plant_seed,
            "redcube": __version__,
            "plant": system.plant.model if system.plant else None,
            "base_step_ms": system.base_step_ms,
            "subsystems": {
                s.key: s.period_ms for s in sorted(system.subsystems(), key=lambda s: s.key)
            },
            **trace_layout(system),
        }

    def _duration_ms(self) -> int | None:
        if self.options.duration_s is not None:
            return int(round(self.options.duration_s * 1000))
        if self.plant is None:
            return int(DEFAULT_DURATION_S * 1000)
        try:
            natural = self.plant.duration_ms()
        except Exception as exc:
            raise RunError(
                f"plant {type(self.plant).__name__}.duration_ms() raised {describe(exc)}"
            ) from None
        if natural is None:
            return int(round(type(self.plant).default_duration_s * 1000))
        return int(natural)

    def _t_ms(self) -> int:
        return self.interp.t_ms if self.interp is not None else 0

    def close(self) -> None:
        """Close the observers, summarise and close the plant, end the trace: each step
        whatever the others did."""
        for observer in self.observers:
            try:
                observer.close()
            except Exception as exc:
                self._fail(f"{observer.name} failed: {describe(exc)}")
        if self.plant is not None:
            try:
                self.plant_summary = to_json(self.plant.summary())
            except Exception as exc:
                self._fail(plant_fault(self.plant, "summarising the run", self._t_ms(), exc))
            try:
                self.plant.close()
            except Exception as exc:
                self._fail(plant_fault(self.plant, "closing", self._t_ms(), exc))
        if self.trace is None and self.options.trace is not None:
            try:  # the run stopped before the trace was opened: it still gets its end
                self.trace = TraceWriter(self.options.trace, header=self._header())
            except OSError as exc:
                self._fail(f"cannot write the trace: {exc}")
        if self.trace is not None and not self.trace.ended:
            self.trace.end(self.outcome.t_ms, self.outcome.reason, self.outcome.message)

    def _fail(self, error: RunError | str) -> None:
        if self.outcome.reason != "error":
            self.outcome = RunOutcome("error", self.outcome.t_ms, str(error))


def json_safe(value: Any) -> Any:
    """`value` with whatever JSON cannot hold made into text: a plant's summary may hold a
    set or a NaN, and the report must still be written (and be valid JSON)."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if value is None or isinstance(value, (str, int, float)):
        return value
    return repr(value)


REPORT_DIGITS = 6
"""The report's numbers: 6 significant digits, and never fewer decimals than 3 (a time in
seconds keeps its milliseconds)."""


def rounded(value: Any) -> Any:
    """`value` with every float rounded as REPORT_DIGITS says (2.9210000000000003 is
    2.921); what is not a float is left as it is."""
    if isinstance(value, float):
        if not math.isfinite(value) or value == 0.0:
            return value
        digits = max(3, REPORT_DIGITS - 1 - math.floor(math.log10(abs(value))))
        return round(value, digits)
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(rounded(v) for v in value)
    return value


def _plant_seed(plant: Plant) -> int:
    try:
        return int(plant.seed)
    except Exception as exc:
        raise RunError(f"plant {type(plant).__name__}.seed raised {describe(exc)}") from None


def build_report(
    system: ir.System,
    interp: Interpreter | None,
    outcome: RunOutcome,
    wall_s: float,
    seed: int,
    plant_summary: dict[str, Any] | None,
) -> dict[str, Any]:
    """The run's report: outcome, times, per-subsystem timing and behaviours, final memory,
    and the plant's own summary under `plant`."""
    sim_s = outcome.t_ms / 1000.0
    report: dict[str, Any] = {
        "spec": system.file,
        "seed": seed,
        "outcome": outcome.reason,
        "message": outcome.message,
        "sim_time_s": round(sim_s, 3),
        "wall_time_s": round(wall_s, 3),
        "real_time_factor": round(sim_s / wall_s, 3) if wall_s > 0 else None,
        "subsystems": interp.timing() if interp is not None else {},
        "behaviours": (
            {
                name: {"selected": r.selections, "steps": r.behaviour_steps}
                for name, r in interp.runners.items()
            }
            if interp is not None
            else {}
        ),
        "final_memory": (
            {name: to_json(dict(r.memory)) for name, r in interp.runners.items()}
            if interp is not None
            else {}
        ),
    }
    if system.plant is not None:
        report["plant"] = {"model": system.plant.model, **(plant_summary or {})}
    return report


__all__ = ["LiveRun", "RunOptions", "RunResult", "SnapshotError", "run_system"]
