"""A trace's fields as time series: which fields there are, and their values over time.

A field path names a subsystem's memory field or a field of one of its buffers, and
optionally one component of it:

    c1.memory.track_p        a vector: one curve per component
    c1.x_e.T_0E_c            a pose: x, y, z and yaw
    c1.x_e.T_0E_c.z          one component (x, y, z, roll, pitch, yaw; 0, 1, … of a vector)
    c1.memory.STATUS         an enum: a step curve over its values
    a2.c.memory.n            in a system of several agents, the subsystem is named by its
                             agent: AGENT.SUBSYSTEM (its key in the trace)

Memory values are the memory a step left (the trace holds it whenever it changed), from the
header's initial memory on. An output buffer's values are the subsystem's writes; an input
buffer's are its peer's writes to it (the header says which peer fills it). Readings of a
real device are not traced, so an input buffer filled by a device has no series.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec.source import did_you_mean
from redcube.spec.types import POSE_PARTS, REGISTRY, VECTOR_NAMES, Kind, pose_parts, to_number

__all__ = ["POSE_PARTS", "VECTOR_NAMES", "pose_parts", "to_number"]


@dataclass(frozen=True)
class FieldRef:
    """`sub.target.name[.component]`: target is `memory` or a buffer of `sub`."""

    sub: str
    target: str
    name: str
    component: str | None = None

    def __str__(self) -> str:
        return ".".join(p for p in (self.sub, self.target, self.name, self.component) if p)


def parse_ref(text: str) -> FieldRef:
    """A field path as typed; SpecError when it does not have the form. Which leading
    parts name the subsystem (`c1`, or `a2.c` in a system of several agents) is settled
    against the trace's subsystems by `bind_ref`; until then a path of five parts has a
    two-part subsystem and a shorter one a one-part subsystem."""
    parts = text.strip().split(".")
    if len(parts) not in (3, 4, 5) or not all(parts):
        raise SpecError(
            [
                Diagnostic(
                    Location("--field"),
                    f"'{text}' is not a field path",
                    hint="write SUBSYSTEM.memory.NAME or SUBSYSTEM.BUFFER.FIELD, optionally "
                    "followed by a component (.x, .z, .yaw, .0), e.g. c1.memory.track_p "
                    "(SUBSYSTEM is AGENT.SUBSYSTEM when the spec has several agents)",
                )
            ]
        )
    if len(parts) == 5:
        return FieldRef(f"{parts[0]}.{parts[1]}", *parts[2:])
    return FieldRef(*parts)  # type: ignore[arg-type]


def bind_ref(ref: FieldRef, subsystems: Iterable[str]) -> FieldRef:
    """`ref` with its subsystem being the longest of `subsystems` (keys: `c1`, `a2.c`) that
    the path starts with and leaves a target and a name after; `ref` unchanged when none
    does (the check then says what is wrong)."""
    parts = str(ref).split(".")
    best = None
    for key in subsystems:
        n = key.count(".") + 1
        if parts[:n] == key.split(".") and len(parts) - n in (2, 3):
            if best is None or n > best:
                best = n
    if best is None:
        return ref
    return FieldRef(".".join(parts[:best]), *parts[best:])  # type: ignore[arg-type]


def bind_refs(refs: Iterable[FieldRef], header: dict[str, Any]) -> list[FieldRef]:
    """Each of `refs` bound (`bind_ref`) to the subsystems the trace's header names."""
    keys = [str(k) for k in _layout(header)] or [str(k) for k in (header.get("subsystems") or {})]
    return [bind_ref(r, keys) for r in refs]


@dataclass
class Series:
    """One field over time: `values` is (samples, components) of floats; an enum or a
    boolean is the index of its value in `levels`."""

    ref: FieldRef
    kind: str  # "number" (an int or a float), or the value type's name
    unit: str | None
    labels: list[str]
    t_s: np.ndarray
    values: np.ndarray
    levels: list[str] | None = None
    source: str = ""  # where the values come from, e.g. "written by e1_1.y_c"
    part: str = ""  # what the title adds for one part of a whole value ('yaw' of a pose)


@dataclass
class _Collector:
    """Gathers, during one pass over a trace, the values of the requested fields."""

    refs: list[FieldRef]
    header: dict[str, Any]
    # (sub, "memory" | buffer written, name) -> list of (t_ms, value)
    wanted: dict[tuple[str, str, str], list[tuple[int, Any]]] = field(default_factory=dict)
    # what the trace holds, for did-you-mean when the header has no layout
    seen: dict[str, dict[str, set[str]]] = field(default_factory=dict)

    def source(self, ref: FieldRef) -> tuple[str, str, str]:
        return source_of(ref, self.header)

    def visit(self, record: dict[str, Any]) -> None:
        if record.get("type") != "step":
            return
        sub, t_ms = record.get("sub"), record.get("t_ms")
        if not isinstance(sub, str) or not isinstance(t_ms, int):
            return
        seen = self.seen.setdefault(sub, {})
        memory = record.get("memory")
        if isinstance(memory, dict):
            seen.setdefault("memory", set()).update(memory)
            for name, value in memory.items():
                key = (sub, "memory", name)
                if key in self.wanted:
                    self.wanted[key].append((t_ms, value))
        writes = record.get("writes")
        if isinstance(writes, dict):
            for buf, values in writes.items():
                if not isinstance(values, dict):
                    continue
                seen.setdefault(buf, set()).update(values)
                for name, value in values.items():
                    key = (sub, buf, name)
                    if key in self.wanted:
                        self.wanted[key].append((t_ms, value))


def source_of(ref: FieldRef, header: dict[str, Any]) -> tuple[str, str, str]:
    """(subsystem, `memory` or output buffer, field) whose values are those of `ref`: an
    input buffer's are its peer's writes."""
    if ref.target == "memory":
        return (ref.sub, "memory", ref.name)
    inputs = _layout(header).get(ref.sub, {}).get("inputs", {})
    if ref.target in inputs:
        peer = str(inputs[ref.target].get("from", ""))
        sub, _, buf = peer.rpartition(".")  # the peer's key may hold a dot: a2.c.y
        return (sub, buf, ref.name)
    return (ref.sub, ref.target, ref.name)


def _layout(header: dict[str, Any]) -> dict[str, Any]:
    layout = header.get("layout")
    return layout if isinstance(layout, dict) else {}


def declared_fields(header: dict[str, Any]) -> dict[str, dict[str, dict[str, Any]]]:
    """sub -> target (memory or buffer) -> field -> its type, from the trace's header."""
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for sub, shape in _layout(header).items():
        targets: dict[str, dict[str, Any]] = {"memory": dict(shape.get("memory", {}))}
        for group in ("inputs", "outputs"):
            for buf, decl in shape.get(group, {}).items():
                targets[buf] = dict(decl.get("fields", {}))
        out[sub] = targets
    return out


def check_refs(refs: Sequence[FieldRef], header: dict[str, Any]) -> None:
    """Refuse, before reading the trace, paths that name nothing the header declares (or
    that no series can come from), each with a did-you-mean."""
    declared = declared_fields(header)
    if not declared:
        return  # an older trace without a layout: checked against its records instead
    problems = [p for p in (_problem(r, declared, header) for r in refs) if p]
    if problems:
        raise SpecError(problems)


def _problem(
    ref: FieldRef, declared: dict[str, dict[str, dict[str, Any]]], header: dict[str, Any]
) -> Diagnostic | None:
    def refuse(message: str, wrong: str, names: Iterable[str], extra: str = "") -> Diagnostic:
        names = sorted(names)
        hint = did_you_mean(wrong, names) or (f"one of: {', '.join(names[:12])}" if names else None)
        return Diagnostic(Location("--field"), f"{ref}: {message}", hint=(hint or "") + extra)

    if ref.sub not in declared:
        return refuse(f"no subsystem '{ref.sub}' in the trace", ref.sub, declared)
    targets = declared[ref.sub]
    if ref.target not in targets:
        return refuse(f"{ref.sub} has no memory or buffer '{ref.target}'", ref.target, targets)
    fields = targets[ref.target]
    if ref.name not in fields:
        what = "memory field" if ref.target == "memory" else f"field in {ref.target}"
        return refuse(f"{ref.sub} has no {what} '{ref.name}'", ref.name, fields)
    inputs = _layout(header)[ref.sub].get("inputs", {})
    peer = str(inputs.get(ref.target, {}).get("from", "."))
    if ref.target in inputs and "." not in peer:
        return Diagnostic(
            Location("--field"),
            f"{ref}: {ref.target} is filled by the device {peer}, whose readings are not in "
            "the trace",
            hint="plot what a subsystem wrote instead (its output buffers, or a memory field)",
        )
    kind = fields[ref.name].get("kind")
    k = _kind(kind)
    if k is not None and not k.plottable:
        return Diagnostic(Location("--field"), f"{ref}: a value of type {kind} has no plot")
    names = list(k.components(fields[ref.name].get("size"))) if k is not None else []
    if ref.component and not names:
        return Diagnostic(
            Location("--field"),
            f"{ref}: {'an' if str(kind)[:1] in 'aeiou' else 'a'} {kind} has no components",
        )
    if ref.component is not None and ref.component not in names:
        return refuse(f"a {kind} has no component '{ref.component}'", ref.component, names)
    return None


def _kind(name: Any) -> Kind | None:
    return REGISTRY.get(name) if isinstance(name, str) else None


def collector(refs: Sequence[FieldRef], header: dict[str, Any]) -> _Collector:
    """A visitor for `read_trace` that gathers the values of `refs`."""
    c = _Collector(list(refs), header)
    for ref in refs:
        c.wanted.setdefault(c.source(ref), [])
    return c


def build_series(c: _Collector) -> list[Series]:
    """The series of every requested field, after the pass; SpecError for a field the
    trace never held (an older trace without a header layout)."""
    declared = declared_fields(c.header)
    problems, series = [], []
    for ref in c.refs:
        key = c.source(ref)
        samples = list(c.wanted.get(key, []))
        decl = declared.get(ref.sub, {}).get(ref.target, {}).get(ref.name, {})
        if key[1] == "memory":
            initial = c.header.get("initial_memory", {}).get(ref.sub, {})
            if ref.name in initial and (not samples or samples[0][0] > 0):
                samples.insert(0, (0, initial[ref.name]))
        if not samples and not declared:
            seen = c.seen.get(ref.sub, {}).get(ref.target, set())
            hint = did_you_mean(ref.name, seen) if seen else did_you_mean(ref.target, c.seen)
            problems.append(Diagnostic(Location("--field"), f"{ref}: not in the trace", hint=hint))
            continue
        series += _series(ref, samples, decl, key)
    if problems:
        raise SpecError(problems)
    return series


def _series(
    ref: FieldRef, samples: list[tuple[int, Any]], decl: dict[str, Any], key: tuple[str, ...]
) -> list[Series]:
    """The series of one field: one, or for a whole pose two (position in m, yaw in deg)."""
    kind = decl.get("kind") or _guess_kind(samples)
    k = _kind(kind)
    unit = decl.get("unit")
    source = "memory" if key[1] == "memory" else f"written by {key[0]}.{key[1]}"
    t = np.array([s[0] / 1000.0 for s in samples], dtype=float)
    values = [s[1] for s in samples]
    if k is not None and k.components(decl.get("size")):
        return _parts(ref, k, str(kind), unit, t, values, source)
    if k is not None and k.enumerable:
        levels = list(k.levels(tuple(decl.get("values") or ()))
                      or dict.fromkeys(k.level(v) for v in values))
        index = {name: i for i, name in enumerate(levels)}
        data = np.array([index.get(k.level(v), math.nan) for v in values], dtype=float)
        return [Series(ref, str(kind), unit, [""], t, data.reshape(-1, 1), levels, source)]
    data = np.array([to_number(v) for v in values], dtype=float).reshape(-1, 1)
    return [Series(ref, "number", unit, [""], t, data, None, source)]


def _parts(
    ref: FieldRef, k: Kind, kind: str, unit: str | None, t: np.ndarray, values: list[Any],
    source: str,
) -> list[Series]:
    """The series of a value of several components (a pose, a vector): one per group the
    type draws, or the one component asked for; angles unwrapped, in degrees."""
    columns = k.columns(values)
    width = len(columns)
    data = np.array([k.numbers(v, width) for v in values], dtype=float).reshape(-1, width)
    angles = [i for i, c in enumerate(columns) if c in k.angles]
    if angles:
        data[:, angles] = np.degrees(np.unwrap(data[:, angles], axis=0))
    groups = k.plot_groups(columns)
    if ref.component is not None:
        column = k.column_of(ref.component, columns)
        name = columns[column]
        default = next((g.unit for g in groups if name in g.names), None)
        u = "deg" if name in k.angles else unit or default
        return [Series(ref, kind, u, [name], t, data[:, [column]], None, source)]
    out = []
    for g in groups:
        u = "deg" if g.names and all(n in k.angles for n in g.names) else unit or g.unit
        picked = data[:, [columns.index(n) for n in g.names]]
        out.append(Series(ref, kind, u, list(g.names), t, picked, None, source, g.title))
    return out


def _guess_kind(samples: list[tuple[int, Any]]) -> str:
    """The type of a field the trace's header does not declare, from its values."""
    for _, v in samples:
        for k in REGISTRY.values():
            if k.json_owns(v):
                return k.name
    return "number"


@dataclass(frozen=True)
class Panel:
    """One plot panel: the fields drawn on the same axes, and its title."""

    refs: tuple[FieldRef, ...]
    title: str | None = None


REFERENCE_PANELS = (
    Panel((FieldRef("c1", "x_e", "T_0E_c", "z"),), "tip height"),
    Panel((FieldRef("c1", "memory", "track_p"),), "tracked cube position"),
    Panel(
        (FieldRef("c1", "y_e", "w_e"), FieldRef("c1", "x_e", "w_c")),
        "gripper opening: commanded, measured",
    ),
    Panel((FieldRef("c1", "memory", "STATUS"),), "STATUS"),
)
"""What `trace plot` draws of the reference agent (specs/agent_a1.yaml) by default."""
GENERIC_MAX = 6
PLOTTABLE = tuple(name for name, k in REGISTRY.items() if k.plottable)


def default_panels(header: dict[str, Any]) -> tuple[list[Panel], bool]:
    """The panels drawn when no field is named: the reference agent's set when the trace
    has its fields, else every plottable memory field (True: keep only those that change)."""
    declared = declared_fields(header)
    if not declared:
        raise SpecError(
            [
                Diagnostic(
                    Location("--field"),
                    "the trace's header does not describe the spec's fields (a trace "
                    "written by an older redcube), so there is no default set",
                    hint="name the fields with --field, e.g. --field c1.memory.track_p",
                )
            ]
        )
    reference = [
        p
        for p in _reference_panels(declared)
        if all(_problem(r, declared, header) is None for r in p.refs)
    ]
    if reference:
        return reference, False
    panels = [
        Panel((FieldRef(sub, "memory", name),))
        for sub in sorted(declared)
        for name, decl in declared[sub]["memory"].items()
        if decl.get("kind") in PLOTTABLE
    ]
    return panels, True


def _reference_panels(declared: dict[str, Any]) -> list[Panel]:
    """REFERENCE_PANELS for every subsystem the reference agent's c1 could be: c1 itself,
    or AGENT.c1 in a system of several agents (each agent's panels titled with its name)."""
    keys = [k for k in sorted(declared) if k == "c1" or k.endswith(".c1")]
    out = []
    for key in keys:
        agent = key[: -len(".c1")] if key != "c1" else ""
        for panel in REFERENCE_PANELS:
            refs = tuple(FieldRef(key, r.target, r.name, r.component) for r in panel.refs)
            title = f"{agent}: {panel.title}" if agent and panel.title else panel.title
            out.append(Panel(refs, title))
    return out


def read_fields(
    path: Any, panels: Sequence[Panel] | None
) -> tuple[Any, list[tuple[Panel, list[Series]]]]:
    """One pass over a trace: its summary (timelines) and the series of each panel's
    fields. `panels` None: the default set. SpecError for a path naming nothing."""
    from redcube.runtime.trace import read_trace

    state: dict[str, Any] = {}

    def on_header(header: dict[str, Any]) -> None:
        chosen, only_changing = (
            ([Panel(tuple(bind_refs(p.refs, header)), p.title) for p in panels], False)
            if panels is not None
            else default_panels(header)
        )
        refs = [r for p in chosen for r in p.refs]
        check_refs(refs, header)
        state.update(panels=chosen, changing=only_changing, collector=collector(refs, header))

    summary = read_trace(path, lambda r: state["collector"].visit(r), check_header=on_header)
    c: _Collector = state["collector"]
    out = []
    for panel in state["panels"]:
        c.refs = list(panel.refs)
        series = build_series(c)
        if state["changing"]:
            series = [s for s in series if _changes(s)]
        if series:
            out.append((panel, series))
    if state["changing"]:
        out = out[:GENERIC_MAX]
    return summary, out


def _changes(series: Series) -> bool:
    rows = series.values[np.isfinite(series.values).all(axis=1)]
    return len(np.unique(rows, axis=0)) > 1
