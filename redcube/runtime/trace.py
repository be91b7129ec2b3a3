"""The run trace: JSON Lines written and flushed as the run goes, and reading it back.

The writer (`TraceWriter`) puts one record per line (docs/semantics.md, "The trace"); the
reader gives the records back in order (`iter_trace`), validated and tolerant of a last line
cut by a crash, and the behaviour timelines of a run (`read_trace`): consecutive steps in
the same behaviour are one span, however many times it was selected in a row (a behaviour
whose terminal condition is `true` is selected at every step).
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from redcube.errors import Diagnostic, Location, SpecError
from redcube.runtime.values import to_json
from redcube.spec import ir


class TraceWriter:
    """Writes one JSON object per line; every line is flushed, so a crash keeps the trace."""

    def __init__(self, path: str | Path, *, header: dict[str, Any]) -> None:
        self.path = Path(path)
        self.ended = False
        self._fh: IO[str] = self.path.open("w", encoding="utf-8", buffering=1)
        self._write({"type": "header", **header})

    def _write(self, record: dict[str, Any]) -> None:
        self._fh.write(json.dumps(record, separators=(",", ":"), default=repr) + "\n")

    def step(self, t_ms: int, sub: str, result: Any, elapsed_ns: int) -> None:
        record: dict[str, Any] = {
            "type": "step",
            "t_ms": t_ms,
            "sub": sub,
            "behaviour": result.behaviour,
            "steps": result.steps,
            "selected": result.selected,
            "ended": result.ended,
        }
        if result.selected:
            record["conditions"] = result.conditions
            record["atoms"] = result.atoms
        if result.writes:
            record["writes"] = to_json(result.writes)
        if result.memory is not None:
            record["memory"] = to_json(result.memory)
        if result.consumed:
            record["consumed"] = list(result.consumed)
        record["compute_us"] = round(elapsed_ns / 1000.0, 1)
        self._write(record)

    def actuate(self, t_ms: int, device: str, values: dict[str, Any]) -> None:
        """A command handed to a real effector in this tick."""
        self._write({"type": "actuate", "t_ms": t_ms, "device": device, "values": to_json(values)})

    def end(self, t_ms: int, reason: str, message: str | None) -> None:
        self._write({"type": "end", "t_ms": t_ms, "reason": reason, "message": message})
        self.ended = True
        self.close()

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.close()


def trace_layout(system: ir.System) -> dict[str, Any]:
    """The header's description of the spec's shape, so that a trace reads without its spec:
    per subsystem its behaviours, its memory fields and its buffers' fields with their types
    (and where each input buffer is filled from: `peer.buffer` or a device), and the initial
    memory. Subsystems are named by key (`ir.Subsystem.key`)."""
    layout: dict[str, Any] = {}
    for s in sorted(system.subsystems(), key=lambda s: s.key):
        layout[s.key] = {
            "behaviours": list(s.behaviours),
            "memory": {n: _type(f.vtype) for n, f in s.memory.items()},
            "inputs": {
                n: {"from": _peer(b), "fields": {f: _type(x.vtype) for f, x in b.fields.items()}}
                for n, b in s.inputs.items()
            },
            "outputs": {
                n: {"to": _peer(b), "fields": {f: _type(x.vtype) for f, x in b.fields.items()}}
                for n, b in s.outputs.items()
            },
        }
    initial = {
        s.key: to_json({n: f.init for n, f in s.memory.items()})
        for s in sorted(system.subsystems(), key=lambda s: s.key)
    }
    return {"layout": layout, "initial_memory": initial}


def _peer(buffer: ir.Buffer) -> str:
    """A device's name, or the peer subsystem's key and buffer (`a2.c.x_t` between agents)."""
    if buffer.peer_buffer is None:
        return buffer.peer
    return f"{buffer.peer_key}.{buffer.peer_buffer}"


def _type(vtype: Any) -> dict[str, Any]:
    out: dict[str, Any] = {"kind": vtype.kind}
    if vtype.unit:
        out["unit"] = vtype.unit
    if vtype.size:
        out["size"] = vtype.size
    if vtype.values:
        out["values"] = list(vtype.values)
    return out


# -- reading -----------------------------------------------------------------------------


def _refuse(path: Path, message: str, line: int = 0) -> SpecError:
    return SpecError([Diagnostic(Location(str(path)[:300], line, 1 if line else 0), message)])


def iter_trace(path: str | Path) -> Iterator[dict[str, Any]]:
    """The records of a trace file in order, the header first; SpecError when the file is
    not a trace. A last line cut by a crash ends the records (what came before is kept)."""
    path = Path(path)
    try:
        found = path.is_file()
    except (OSError, ValueError) as exc:
        raise _refuse(path, f"trace path is not usable: {exc}") from None
    if not found:
        raise _refuse(path, "trace file not found")
    seen_header = False
    with path.open("r", encoding="utf-8", errors="replace") as fh:
        for number, line in enumerate(fh, start=1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except (json.JSONDecodeError, RecursionError):
                if seen_header:
                    return  # a line cut by a crash ends the readable trace
                raise _refuse(path, "not a redcube trace (JSON Lines)", number) from None
            if not seen_header:
                if not isinstance(record, dict) or record.get("type") != "header":
                    raise _refuse(path, "trace does not start with a header", number)
                seen_header = True
            elif not isinstance(record, dict):
                continue
            yield record
    if not seen_header:
        raise _refuse(path, "trace file is empty", 1)


@dataclass
class Span:
    """Consecutive steps of one subsystem in one behaviour: `entries` selections of it in a
    row (1 unless its terminal condition ended it and it was selected again at once), from
    the first step's time to the end of the last step (its time plus the period)."""

    behaviour: str
    start_ms: int
    end_ms: int
    steps: int
    entries: int

    @property
    def duration_ms(self) -> int:
        return self.end_ms - self.start_ms


@dataclass
class BehaviourTotals:
    """One behaviour of one subsystem over a whole trace."""

    entries: int = 0  # times it was selected
    spans: int = 0  # runs of consecutive steps in it
    steps: int = 0
    time_ms: int = 0  # steps times the period: the time it was the active behaviour


@dataclass
class TraceSummary:
    header: dict[str, Any]
    end: dict[str, Any] | None
    timelines: dict[str, list[Span]] = field(default_factory=dict)
    steps: Counter[str] = field(default_factory=Counter)
    behaviours: dict[str, dict[str, BehaviourTotals]] = field(default_factory=dict)
    last_ms: int = 0
    """The time the trace covers: the end record's, or the end of the last step."""

    def period_ms(self, sub: str) -> int:
        return _period(self.header, sub)


def _period(header: dict[str, Any], sub: str) -> int:
    subs = header.get("subsystems")
    period = subs.get(sub) if isinstance(subs, dict) else None
    if isinstance(period, int) and not isinstance(period, bool) and period > 0:
        return period
    base = header.get("base_step_ms")
    return base if isinstance(base, int) and not isinstance(base, bool) and base > 0 else 1


def read_trace(
    path: str | Path,
    visit: Callable[[dict[str, Any]], None] | None = None,
    *,
    check_header: Callable[[dict[str, Any]], None] | None = None,
) -> TraceSummary:
    """Behaviour timelines (merged spans) and totals of a trace file; SpecError when it is
    not one. `check_header` sees the header first (and may refuse it); `visit` sees every
    other record, in the same pass."""
    records = iter_trace(path)
    summary = TraceSummary(next(records), None)
    if check_header is not None:
        check_header(summary.header)
    layout = summary.header.get("layout")
    for sub in summary.header.get("subsystems") or {}:
        summary.timelines.setdefault(str(sub), [])
        declared = layout.get(sub, {}).get("behaviours") if isinstance(layout, dict) else None
        for name in declared if isinstance(declared, list) else ():
            summary.behaviours.setdefault(str(sub), {}).setdefault(str(name), BehaviourTotals())
    for record in records:
        if visit is not None:
            visit(record)
        kind = record.get("type")
        if kind == "end":
            summary.end = record
        elif kind == "step":
            _add_step(summary, record)
    end_t = summary.end.get("t_ms") if summary.end else None
    if isinstance(end_t, int) and not isinstance(end_t, bool):
        summary.last_ms = max(end_t, 0)
        for sub, timeline in summary.timelines.items():  # the last step ends with the run
            last = timeline[-1] if timeline else None
            if last is not None and last.end_ms > summary.last_ms >= last.start_ms:
                summary.behaviours[sub][last.behaviour].time_ms -= last.end_ms - summary.last_ms
                last.end_ms = summary.last_ms
    return summary


def _add_step(summary: TraceSummary, record: dict[str, Any]) -> None:
    sub, behaviour, t_ms = record.get("sub"), record.get("behaviour"), record.get("t_ms")
    if not isinstance(sub, str) or not isinstance(behaviour, str) or not isinstance(t_ms, int):
        return
    period = summary.period_ms(sub)
    summary.steps[sub] += 1
    timeline = summary.timelines.setdefault(sub, [])
    totals = summary.behaviours.setdefault(sub, {}).setdefault(behaviour, BehaviourTotals())
    selected = bool(record.get("selected"))
    span = timeline[-1] if timeline else None
    if span is None or span.behaviour != behaviour:
        span = Span(behaviour, t_ms, t_ms, 0, 0)
        timeline.append(span)
        totals.spans += 1
    if selected or span.entries == 0:
        span.entries += 1
        totals.entries += 1
    span.end_ms = t_ms + period
    span.steps += 1
    totals.steps += 1
    totals.time_ms += period
    summary.last_ms = max(summary.last_ms, span.end_ms)
