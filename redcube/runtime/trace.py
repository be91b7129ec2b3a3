"""The run trace: JSON Lines written and flushed as the run goes, and its summary."""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from redcube.errors import Diagnostic, Location, SpecError
from redcube.runtime.values import to_json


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


@dataclass
class Segment:
    behaviour: str
    start_ms: int
    end_ms: int
    steps: int


@dataclass
class TraceSummary:
    header: dict[str, Any]
    end: dict[str, Any] | None
    timelines: dict[str, list[Segment]] = field(default_factory=dict)
    steps: Counter = field(default_factory=Counter)
    selections: dict[str, Counter] = field(default_factory=lambda: defaultdict(Counter))


def read_trace(path: str | Path) -> TraceSummary:
    """Behaviour timelines and counts of a trace file; SpecError when it is not one."""
    path = Path(path)
    try:
        found = path.is_file()
    except (OSError, ValueError) as exc:
        raise SpecError(
            [Diagnostic(Location(str(path)[:300]), f"trace path is not usable: {exc}")]
        ) from None
    if not found:
        raise SpecError([Diagnostic(Location(str(path)), "trace file not found")])
    summary: TraceSummary | None = None
    open_segments: dict[str, Segment] = {}
    with path.open("r", encoding="utf-8", errors="replace") as fh:
        for number, line in enumerate(fh, start=1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                if summary is not None and number > 1:
                    break  # a line cut by a crash ends the readable trace
                raise SpecError(
                    [Diagnostic(Location(str(path), number, 1), "not a redcube trace (JSON Lines)")]
                ) from None
            if summary is None:
                if not isinstance(record, dict) or record.get("type") != "header":
                    raise SpecError(
                        [
                            Diagnostic(
                                Location(str(path), number, 1), "trace does not start with a header"
                            )
                        ]
                    )
                summary = TraceSummary(record, None)
                continue
            _add(summary, record, open_segments)
    if summary is None:
        raise SpecError([Diagnostic(Location(str(path), 1, 1), "trace file is empty")])
    return summary


def _add(summary: TraceSummary, record: dict[str, Any], open_segments: dict[str, Segment]) -> None:
    if record.get("type") == "end":
        summary.end = record
        return
    if record.get("type") != "step":
        return
    sub, behaviour, t_ms = record["sub"], record["behaviour"], record["t_ms"]
    summary.steps[sub] += 1
    seg = open_segments.get(sub)
    if record.get("selected") or seg is None:
        seg = Segment(behaviour, t_ms, t_ms, 0)
        open_segments[sub] = seg
        summary.timelines.setdefault(sub, []).append(seg)
        summary.selections[sub][behaviour] += 1
    seg.end_ms = t_ms
    seg.steps += 1
