"""The multi-rate interpreter: one tick at a time, sense → compute → commit → actuate → advance.

It knows nothing about any particular agent: it runs the checked intermediate form of any
spec, with or without a plant (see docs/semantics.md for the rules implemented here).
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from redcube.errors import RunError, SnapshotError
from redcube.plants.base import Plant
from redcube.runtime.compiled import (
    RunStats,
    StepResult,
    SubsystemRunner,
    SubsystemState,
    commit,
    compiled_system,
    deliver,
    step,
)
from redcube.runtime.faults import describe, internal_fault, plant_fault
from redcube.runtime.observe import Observer, RunView
from redcube.runtime.trace import TraceWriter
from redcube.spec import ir
from redcube.spec.types import conforms, write_check

STEP_CLOCK = time.thread_time_ns
"""What a step is charged: the CPU time of the thread running it (selection, transition
functions, terminal condition). Other programs sharing the cores, the video encoder (a
process of its own) and the plant's work between steps are not charged to it; wall-clock
time would charge whatever else the machine did meanwhile."""


@dataclass
class StepTimes:
    """Compute time of every step of one subsystem, in nanoseconds (STEP_CLOCK).

    An overrun is a step whose compute time exceeded the subsystem's period: the step alone
    took longer than the time until the subsystem's next step, so on a real controller of
    this speed it would have missed its deadline. It measures the step, not the tick: the
    sensing before it, the other subsystems' steps in the same tick and the plant are not
    in it.
    """

    period_ms: int
    ns: array[int]

    def summary(self) -> dict[str, Any]:
        data = (
            np.frombuffer(self.ns, dtype=np.int64) if len(self.ns) else np.zeros(0, dtype=np.int64)
        )
        ms = data / 1e6

        def pct(q: float) -> float:
            return round(float(np.percentile(ms, q)), 4) if len(ms) else 0.0

        return {
            "period_ms": self.period_ms,
            "steps": int(len(ms)),
            "compute_ms": {
                "p50": pct(50),
                "p99": pct(99),
                "max": round(float(ms.max()), 4) if len(ms) else 0.0,
            },
            "overruns": int(np.count_nonzero(ms > self.period_ms)),
        }


@dataclass(frozen=True, eq=False)
class RunSnapshot:
    """A run's whole state between two ticks (`Interpreter.snapshot`): the scheduler's
    clock, every subsystem's state and statistics, the steps' times, the run's view and the
    plant's own snapshot (its world and its generators). Restoring it makes the run go on
    exactly as it went on from here; it can be restored any number of times."""

    system: ir.System
    tick: int
    t_ms: int
    states: Mapping[str, SubsystemState]
    stats: Mapping[str, RunStats]
    times: Mapping[str, array[int]]
    view: Any
    plant: Any = field(default=None)


@dataclass
class RunOutcome:
    reason: str  # "duration" | "finished" | "interrupted" | "error"
    t_ms: int
    message: str | None = None


class Interpreter:
    """Executes a System tick by tick; holds all run-time state (the System stays frozen)."""

    def __init__(
        self,
        system: ir.System,
        *,
        plant: Plant | None = None,
        trace: TraceWriter | None = None,
        check_contracts: bool = False,
        clock: Callable[[], int] = STEP_CLOCK,
        observers: Sequence[Observer] = (),
    ) -> None:
        devices_used = [d for d in system.devices if self._bound(system, d)]
        if devices_used and plant is None:
            raise RunError(
                f"the spec binds devices ({', '.join(devices_used)}) but has no plant to run them"
            )
        self.system = system
        self.plant = plant
        self.trace = trace
        self.clock = clock
        self.base_ms = system.base_step_ms
        # Subsystems are identified by key (`ir.Subsystem.key`: `AGENT.NAME` when the system
        # has several agents), and stepped, committed and traced in key order.
        subs = sorted(system.subsystems(), key=lambda s: s.key)
        compiled = compiled_system(system, check_contracts=check_contracts)
        self.runners = {s.key: SubsystemRunner(compiled[s.key]) for s in subs}
        """Each subsystem's compiled form (shared by every run of the system), its state in
        this run and this run's statistics, by key."""
        self.times = {s.key: StepTimes(s.period_ms, array("q")) for s in subs}
        self.every = {s.key: s.period_ms // self.base_ms for s in subs}
        self.routes = self._routes(subs)
        # Each device is sensed once per its own period, whatever the number of readers.
        self.sensors = [
            (d.name, d.period_ms // self.base_ms, self._readers(subs, d.name), d)
            for d in system.devices.values()
            if self._readers(subs, d.name)
        ]
        self._channel_checks = {d.name: channel_checks(d) for d in system.devices.values()}
        self.tick = 0
        self.duration_ms: int | None = None
        self.observers = tuple(observers)
        self.view = RunView(self.runners, self.base_ms)
        """What observers and the plant see of the run after each tick (runtime/observe.py)."""
        self._watching = False

    @staticmethod
    def _bound(system: ir.System, device: str) -> bool:
        return any(
            b.peer_buffer is None and b.peer == device
            for s in system.subsystems()
            for b in (*s.inputs.values(), *s.outputs.values())
        )

    @staticmethod
    def _routes(subs: list[ir.Subsystem]) -> dict[tuple[str, str], tuple[str, str | None]]:
        """(subsystem key, output buffer) -> (the peer subsystem's key, or the device, and the
        peer's input buffer, or None for a device). A buffer between agents is routed like
        one inside an agent: by the peer's key."""
        return {
            (s.key, b.name): (b.peer if b.peer_key is None else b.peer_key, b.peer_buffer)
            for s in subs
            for b in s.outputs.values()
        }

    @staticmethod
    def _readers(subs: list[ir.Subsystem], device: str) -> list[tuple[str, str]]:
        return [
            (s.key, b.name)
            for s in subs
            for b in s.inputs.values()
            if b.peer_buffer is None and b.peer == device
        ]

    @property
    def t_ms(self) -> int:
        return self.tick * self.base_ms

    # -- one tick ----------------------------------------------------------------------
    def step(self) -> None:
        tick, t_ms = self.tick, self.tick * self.base_ms
        plant = self.plant
        sensed: dict[str, dict[str, Any]] = {}
        for device, every, readers, decl in self.sensors:
            if tick % every == 0:
                values = self._sense(device, decl, t_ms)
                if values is not None:
                    sensed[device] = values
                    for sub, buf in readers:
                        deliver(self.runners[sub].state, buf, values)
        t = t_ms / 1000.0
        results: list[tuple[SubsystemRunner, StepResult, int]] = []
        clock = self.clock
        want_atoms = self.trace is not None
        for name, runner in self.runners.items():
            if tick % self.every[name]:
                continue
            start = clock()
            result = step(runner.compiled, runner.state, t, want_atoms)
            elapsed = clock() - start
            self.times[name].ns.append(elapsed)
            results.append((runner, result, elapsed))
        commands = self._commit(results)
        if self.trace is not None:
            for runner, result, elapsed in results:
                self.trace.step(t_ms, runner.key, result, elapsed)
        if plant is not None:
            for device, values in commands:
                try:
                    plant.actuate(device, values)
                except Exception as exc:
                    raise plant_fault(plant, f"actuating {device}", t_ms, exc) from None
                if self.trace is not None:
                    self.trace.actuate(t_ms, device, values)
        self.view._after_tick(t_ms, results, sensed)
        for observer in self.observers:
            try:
                observer.tick(self.view)
            except Exception as exc:
                raise observer_fault(observer, t_ms, exc) from None
        if plant is not None:
            try:
                plant.advance(self.base_ms)
            except Exception as exc:
                raise plant_fault(plant, "advancing", t_ms, exc) from None
        self.tick += 1

    def _sense(self, device: str, decl: ir.Device, t_ms: int) -> dict[str, Any] | None:
        """A device's outputs from the plant, checked against the spec's channels."""
        try:
            values = self.plant.sense(device)  # type: ignore[union-attr]
        except Exception as exc:
            raise plant_fault(self.plant, f"sensing {device}", t_ms, exc) from None
        if values is None:
            return None
        if type(values) is dict and _accepted(self._channel_checks[device], values):
            return values
        problem = check_sensed(decl, values)
        if problem is not None:
            raise RunError(
                f"t = {t_ms / 1000:.3f} s: plant '{type(self.plant).__name__}' gave device "
                f"{device} {problem}",
                decl.location,  # the device as the spec declares its channels
            )
        return values if type(values) is dict else dict(values)

    def _commit(
        self, results: list[tuple[SubsystemRunner, StepResult, int]]
    ) -> list[tuple[str, dict[str, Any]]]:
        for runner, result, _ in results:
            commit(runner.state, result)
            runner.stats.count(result)
        commands = []
        for runner, result, _ in results:
            for buf, values in result.writes.items():
                peer, peer_buf = self.routes[(runner.key, buf)]
                if peer_buf is None:
                    commands.append((peer, values))
                else:
                    deliver(self.runners[peer].state, peer_buf, values)
        return commands

    # -- snapshot and restore ----------------------------------------------------------
    def snapshot(self) -> RunSnapshot:
        """The run's whole state now, between two ticks (see RunSnapshot). SnapshotError
        when the plant cannot snapshot its world (`Plant.snapshot`) or observers (a video,
        a Rerun recording) watch the run: what they wrote cannot be taken back."""
        self._restorable("snapshot")
        plant_state = None
        if self.plant is not None:
            try:
                plant_state = self.plant.snapshot()
            except SnapshotError:
                raise
            except Exception as exc:
                raise plant_fault(self.plant, "taking a snapshot", self.t_ms, exc) from None
        return RunSnapshot(
            system=self.system,
            tick=self.tick,
            t_ms=self.t_ms,
            states={k: r.state.copy() for k, r in self.runners.items()},
            stats={k: r.stats.copy() for k, r in self.runners.items()},
            times={k: array("q", t.ns) for k, t in self.times.items()},
            view=self.view._snapshot(),
            plant=plant_state,
        )

    def restore(self, snapshot: RunSnapshot) -> None:
        """Put the run back in the state of `snapshot` (taken from a run of the same
        system): from here it goes on exactly as it did from the snapshot. The trace is
        not rewound: the caller writes the continuation where it wants (`self.trace`)."""
        self._restorable("restore")
        if snapshot.system is not self.system:
            raise SnapshotError("the snapshot was taken from a run of another system")
        if self.plant is not None:
            try:
                self.plant.restore(snapshot.plant)
            except SnapshotError:
                raise
            except Exception as exc:
                raise plant_fault(self.plant, "restoring a snapshot", snapshot.t_ms, exc) from None
        for key, runner in self.runners.items():
            runner.state = snapshot.states[key].copy()
            runner.stats = snapshot.stats[key].copy()
        for key, times in self.times.items():
            times.ns = array("q", snapshot.times[key])
        self.view._restore(snapshot.view)
        self.tick = snapshot.tick

    def _restorable(self, what: str) -> None:
        if self.observers:
            names = ", ".join(o.name for o in self.observers)
            raise SnapshotError(
                f"cannot {what} a run watched by {names}: what it wrote cannot be taken back"
            )

    # -- a whole run -------------------------------------------------------------------
    def run(
        self,
        duration_ms: int | None = None,
        *,
        progress: Callable[[int], None] | None = None,
        progress_every_ms: int = 100,
        end_trace: bool = True,
    ) -> RunOutcome:
        """Run until the duration, the plant finishing, an error or Ctrl-C; the trace is kept.

        With `end_trace` false the caller writes the trace's end record (the session does,
        after the plant's summary and close, which can still fail). `progress` is called
        every `progress_every_ms` of simulated time with the time; `self.duration_ms` holds
        the duration meanwhile (for a progress bar)."""
        self.duration_ms = duration_ms
        end_tick = None if duration_ms is None else -(-duration_ms // self.base_ms)
        every = max(1, progress_every_ms // self.base_ms)
        outcome: RunOutcome
        try:
            if not self._watching:
                self._start_watching()
                self._watching = True
            while True:
                if end_tick is not None and self.tick >= end_tick:
                    outcome = RunOutcome("duration", self.t_ms)
                    break
                if self.plant is not None and self._finished():
                    outcome = RunOutcome("finished", self.t_ms)
                    break
                self.step()
                if progress is not None and self.tick % every == 0:
                    progress(self.t_ms)
        except RunError as exc:
            outcome = RunOutcome("error", self.t_ms, str(exc))
        except Exception as exc:  # a bug of redcube's own; still ends with the report
            outcome = RunOutcome("error", self.t_ms, internal_fault(exc))
        except KeyboardInterrupt:
            outcome = RunOutcome("interrupted", self.t_ms, "interrupted by the user")
        if self.trace is not None and end_trace:
            self.trace.end(outcome.t_ms, outcome.reason, outcome.message)
        return outcome

    def _start_watching(self) -> None:
        """Hand the view to the plant (`Plant.observe`) and start the observers."""
        if self.plant is not None:
            try:
                self.plant.observe(self.view)
            except Exception as exc:
                raise plant_fault(self.plant, "starting to observe the run", 0, exc) from None
        for observer in self.observers:
            try:
                observer.start(self.view)
            except Exception as exc:
                raise observer_fault(observer, 0, exc) from None

    def _finished(self) -> bool:
        try:
            return bool(self.plant.finished)  # type: ignore[union-attr]
        except Exception as exc:
            raise plant_fault(
                self.plant, "telling whether it has finished", self.t_ms, exc
            ) from None

    def timing(self) -> dict[str, dict[str, Any]]:
        return {name: t.summary() for name, t in self.times.items()}


def observer_fault(observer: Observer, t_ms: int, exc: BaseException) -> RunError:
    """The RunError for an observer (a video, a recording) that raised."""
    return RunError(f"t = {t_ms / 1000:.3f} s: {observer.name} failed: {describe(exc)}")


class _Misfit(Exception):
    """A sensed value the fast path does not accept (`check_sensed` then says why)."""


def _misfit(value: Any) -> Any:
    raise _Misfit


def channel_checks(device: ir.Device) -> tuple[tuple[str, Callable[[Any], Any]], ...]:
    """The fast path of `check_sensed`, made once per device: each output channel with its
    type's write check (`Kind.write_check`: a few hundred nanoseconds for the common
    representation), which raises _Misfit for anything it does not accept."""
    return tuple((ch, write_check(f.vtype, _misfit)) for ch, f in device.outputs.items())


def _accepted(checks: tuple[tuple[str, Callable[[Any], Any]], ...], values: dict[str, Any]) -> bool:
    """Whether a reading has exactly the channels and each passes its fast check: sound,
    not complete — a reading it does not accept goes to `check_sensed`, which decides."""
    if len(values) != len(checks):
        return False
    try:
        for ch, check in checks:
            check(values[ch])
    except (_Misfit, KeyError):
        return False
    return True


def check_sensed(device: ir.Device, values: Any) -> str | None:
    """None when a plant's reading has exactly the device's output channels, each of its
    declared type; else what is wrong."""
    if not isinstance(values, Mapping):
        return f"a {type(values).__name__}, not a mapping of its channels"
    outputs = device.outputs
    if len(values) != len(outputs) or any(ch not in values for ch in outputs):
        missing = sorted(set(outputs) - set(values))
        extra = sorted(set(values) - set(outputs))
        return "channels " + "; ".join(
            part
            for part in (
                f"missing {', '.join(missing)}" if missing else "",
                f"undeclared {', '.join(map(str, extra))}" if extra else "",
            )
            if part
        )
    for ch, f in outputs.items():
        problem = conforms(f.vtype, values[ch])
        if problem:
            return f"channel '{ch}': {problem}"
    return None
