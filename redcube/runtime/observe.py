"""Watching a run from outside its steps: the run's view and the observers that read it.

A video, a Rerun recording or any other viewer needs, tick by tick, what the subsystems
are doing: the behaviour each is in, its memory, what it last wrote to each output buffer,
what the devices gave. The interpreter keeps a `RunView` of that up to date after every
tick's commit, and calls each `Observer` then; observers run outside the steps' timing, so
what they cost is charged to no subsystem. The plant is handed the same view
(`Plant.observe`), e.g. to draw each frame of its video.

The view shows the run's own values (poses as `pinocchio.SE3`, vectors as arrays): read
them, never change them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from redcube.spec import ir

if TYPE_CHECKING:
    from redcube.runtime.compiled import SubsystemRunner


@dataclass(frozen=True)
class Written:
    """The values last written to an output buffer, and the time of the step that wrote
    them."""

    t_ms: int
    values: Mapping[str, Any]


class RunView:
    """A read-only view of a run in progress, as it stands after the last tick's commit."""

    def __init__(self, runners: Mapping[str, SubsystemRunner], base_step_ms: int) -> None:
        self._runners = runners
        self.base_step_ms = base_step_ms
        self.t_ms = -base_step_ms
        """The time of the last tick made (before the first: minus one base step)."""
        self._behaviour: dict[str, str] = {}
        self._stepped_at: dict[str, int] = {}
        self._written: dict[tuple[str, str], Written] = {}
        self._sensed: Mapping[str, Mapping[str, Any]] = {}

    @property
    def subsystems(self) -> list[str]:
        """The subsystems' keys (`ir.Subsystem.key`: `AGENT.NAME` when the system has several
        agents), in key order; every method below names a subsystem by its key."""
        return list(self._runners)

    def subsystem(self, sub: str) -> ir.Subsystem:
        """The subsystem as the spec declares it (behaviours, memory, buffers)."""
        return self._runners[sub].sub

    def behaviour(self, sub: str) -> str | None:
        """The behaviour of the subsystem's latest step (None before its first)."""
        return self._behaviour.get(sub)

    def stepped(self, sub: str) -> bool:
        """Whether the subsystem made a step in the last tick."""
        return self._stepped_at.get(sub) == self.t_ms

    def memory(self, sub: str) -> Mapping[str, Any]:
        """The subsystem's memory now."""
        return MappingProxyType(self._runners[sub].memory)

    def written(self, sub: str, buffer: str) -> Written | None:
        """What the subsystem last wrote to one of its output buffers, and when."""
        return self._written.get((sub, buffer))

    def sensed(self, device: str) -> Mapping[str, Any] | None:
        """What the device gave in the last tick (None: not sensed, or nothing new)."""
        return self._sensed.get(device)

    def _snapshot(self) -> tuple[Any, ...]:
        """The view's own state, for a snapshot of the run (values are never changed in
        place, so the mappings are copied, not their values)."""
        return (
            self.t_ms,
            dict(self._behaviour),
            dict(self._stepped_at),
            dict(self._written),
            self._sensed,
        )

    def _restore(self, state: tuple[Any, ...]) -> None:
        t_ms, behaviour, stepped_at, written, sensed = state
        self.t_ms = t_ms
        self._behaviour, self._stepped_at = dict(behaviour), dict(stepped_at)
        self._written, self._sensed = dict(written), sensed

    def _after_tick(
        self, t_ms: int, results: Iterable[tuple[Any, Any, int]], sensed: Mapping[str, Any]
    ) -> None:
        """The interpreter's update after a tick's commit."""
        self.t_ms = t_ms
        self._sensed = sensed
        for runner, result, _ in results:
            self._behaviour[runner.key] = result.behaviour
            self._stepped_at[runner.key] = t_ms
            for buffer, values in result.writes.items():
                self._written[(runner.key, buffer)] = Written(t_ms, values)


@dataclass(frozen=True)
class CameraReport:
    """Where a receptor reading a camera says what it saw: a pose in the camera frame,
    `buffer.pose` (named `T_C…` by the spec's monogram convention: the pose of something
    in frame C, e.g. r1_1's `T_CG_c`), with its width `buffer.width` when the buffer has a
    float field `w` or `width`."""

    sub: str  # the subsystem's key
    buffer: str
    pose: str
    width: str | None
    device: str


def camera_reports(
    subsystems: Iterable[ir.Subsystem], cameras: Iterable[str]
) -> list[CameraReport]:
    """The camera-frame poses written by the subsystems that read one of `cameras`."""
    cameras = set(cameras)
    out = []
    for sub in sorted(subsystems, key=lambda s: s.key):
        devices = [
            b.peer for b in sub.inputs.values() if b.peer_buffer is None and b.peer in cameras
        ]
        if not devices:
            continue
        for buffer in sub.outputs.values():
            fields = buffer.fields
            width = next(
                (n for n in ("w", "width") if n in fields and fields[n].vtype.kind == "float"),
                None,
            )
            for name, f in fields.items():
                if f.vtype.kind == "pose" and name.startswith("T_C"):
                    out.append(CameraReport(sub.key, buffer.name, name, width, devices[0]))
    return out


class Observer:
    """Sees a run tick by tick, outside the steps' timing. Every method has a default that
    does nothing; the run calls `start` before the first tick, `tick` after each tick's
    commit and actuation (before the plant advances), `close` once, however the run ended.
    What an observer raises stops the run with an error, like a plant's fault."""

    name = "observer"
    """How messages name it, e.g. 'the Rerun recording'."""

    def start(self, view: RunView) -> None:
        """The run is about to make its first tick."""

    def tick(self, view: RunView) -> None:
        """A tick has been made: `view` shows its results."""

    def close(self) -> None:
        """The run has ended; write what is left and release what is held."""
