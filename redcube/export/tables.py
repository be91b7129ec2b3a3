"""The description's tables: memory, buffers, devices, time steps and what they imply.

Columns follow the seed's lists of memory and buffer contents: symbol, name, meaning, type,
unit, initial value. Values are written as the spec would write them (a pose as `xyz` in
metres and `rpy` in degrees), so a reader can compare the table with the YAML.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from redcube.export import formulas as fx
from redcube.export.document import Block, Inline, Paragraph, Table, code, math, strong, text
from redcube.spec import ir
from redcube.spec.types import ValueType, unit_text, without_unit
from redcube.spec.types import text as type_value_text

FIELD_HEADER = ("Symbol", "Name", "Meaning", "Type", "Unit", "Initial value")
FIELD_WIDTHS = ("l", "l", "p{4.6cm}", "p{2.8cm}", "l", "p{3.2cm}")


def extension_note(reason: str | None) -> Inline:
    """The visible mark of something the seed does not have, with its reason, as a sentence
    that follows a finished one."""
    if not reason:
        return ()
    return (text(" "), strong("Extension:"), text(f" {reason.rstrip('.')}."))


def type_text(vtype: Any) -> str:
    return without_unit(vtype)


def value_text(value: Any, kind: str | ValueType) -> str:
    """A run-time value as the spec would write it (its type's text, from the registry)."""
    return type_value_text(ValueType(kind) if isinstance(kind, str) else kind, value)


def _number(value: float) -> str:
    text_ = f"{value:.6g}"
    return "0" if text_ == "-0" else text_


def _meaning(f: ir.Field) -> Inline:
    if not f.extension:
        return (text(f.meaning or ""),)
    head = (text(f.meaning.rstrip(".") + "."),) if f.meaning else ()
    return (*head, *extension_note(f.extension))


def field_row(f: ir.Field, *, with_init: bool) -> tuple[Inline, ...]:
    symbol: Inline = (math(f.symbol),) if f.symbol else (code(f.name),)
    init = "—"
    if with_init:
        init = value_text(f.init, f.vtype)
        if f.derived:
            init += f" (= {f.derived})"
        if f.device_param:
            init += f" ({f.device_param}, a device parameter)"
    return (symbol, (code(f.name),), _meaning(f), (text(type_text(f.vtype)),),
            (text(unit_text(f.vtype) or "—"),), (text(init),))


def memory_table(sub: ir.Subsystem) -> Table:
    rows = tuple(field_row(f, with_init=True) for f in sub.memory.values())
    return Table(FIELD_HEADER, rows, FIELD_WIDTHS)


def buffer_table(buf: ir.Buffer) -> Table:
    rows = tuple(field_row(f, with_init=False)[:5] for f in buf.fields.values())
    return Table(FIELD_HEADER[:5], rows, FIELD_WIDTHS[:5])


def inter_agent_table(links: list[tuple[ir.Subsystem, ir.Buffer]]) -> Table:
    """One row per inter-agent buffer: the writing end, the reading end, the fields."""
    rows = []
    for sub, buf in links:
        fields = ", ".join(f"{n}: {f.vtype}" for n, f in buf.fields.items())
        meaning = buf.meaning or ""
        rows.append(((code(f"{sub.key}.{buf.name}"),), (code(f"{buf.peer_key}.{buf.peer_buffer}"),),
                     (text(fields),), (text(meaning),)))
    return Table(("From", "To", "Fields", "Meaning"), tuple(rows), ("l", "l", "p{4cm}", "p{4cm}"))


def device_table(system: ir.System) -> Table:
    header = ("Device", "Kind", "Time step", "Port", "Symbol", "Meaning", "Type", "Unit")
    rows = []
    for d in system.devices.values():
        ports = [("takes", f) for f in d.inputs.values()]
        ports += [("gives", f) for f in d.outputs.values()]
        head: tuple[Inline, ...] = ((code(d.name),), (text(d.kind.replace("_", " ")),),
                                    (text(f"{d.period_ms} ms"),))
        if not ports:
            rows.append((*head, (text("—"),), (text(""),), (text(d.meaning or ""),),
                         (text(""),), (text(""),)))
        for i, (way, f) in enumerate(ports):
            lead = head if i == 0 else ((text(""),),) * 3
            meaning = (text(d.meaning + ": "),) if i == 0 and d.meaning else ()
            sym: Inline = (math(f.symbol),) if f.symbol else (text("—"),)
            rows.append((*lead, (text(f"{way} "), code(f.name)), sym, meaning + _meaning(f),
                         (text(type_text(f.vtype)),), (text(unit_text(f.vtype) or "—"),)))
    widths = ("l", "l", "l", "l", "l", "p{4cm}", "l", "l")
    return Table(header, tuple(rows), widths)


def length_text(metres: float, unit: str) -> str:
    """A travel in the unit of its speed, in mm or cm when that unit is the metre."""
    if unit != "m":
        return f"{_number(metres)} {unit}".strip()
    mm = metres * 1000.0
    if mm < 10:
        return f"{_number(mm)} mm"
    if mm < 1000:
        return f"{_number(mm / 10)} cm"
    return f"{_number(metres)} m"


def _steps_rows(system: ir.System) -> list[tuple[Inline, ...]]:
    rows: list[tuple[Inline, ...]] = []
    for agent in system.agents.values():
        control = agent.control
        for s in agent.subsystems.values():
            ratio = "—"
            if control is not None and s is not control:
                r = Fraction(control.period_ms, s.period_ms)
                ratio = str(r.numerator) if r.denominator == 1 else f"{r.numerator}/{r.denominator}"
            rows.append(((code(s.key),), (math(fx.subsystem_symbol(s)),), (text(s.title),),
                         (text(f"{s.period_ms} ms"),), (text(ratio),),
                         (text(s.period_reason or "—"),)))
    for d in system.devices.values():
        rows.append(((code(d.name),), (math(d.symbol),) if d.symbol else (text("—"),),
                     (text(d.kind.replace("_", " ")),), (text(f"{d.period_ms} ms"),), (text("—"),),
                     (text("the device's own rate"),)))
    return rows


def _travel_rows(system: ir.System) -> list[tuple[Inline, ...]]:
    periods = {s.key: s.period_ms for s in system.subsystems()}
    periods |= {d.name: d.period_ms for d in system.devices.values()}
    rows: list[tuple[Inline, ...]] = []
    for a in system.assumptions.values():
        unit = (a.unit or "").split("/")[0]
        for name in a.travel_per_step:
            if name in periods:
                travel = a.value * periods[name] / 1000.0
                speed = f"{a.value:g} {a.unit or ''}".strip()
                rows.append(((code(a.name),), (text(a.meaning or ""),), (text(speed),),
                             (code(name),), (text(f"{periods[name]} ms"),),
                             (text(length_text(travel, unit)),)))
    return rows


def time_tables(system: ir.System) -> list[Block]:
    """The time-step table and, when the spec states speeds, the travel per step."""
    out: list[Block] = [Table(("Name", "Symbol", "Kind", "Time step", "Control step / step", "Why"),
                              tuple(_steps_rows(system)),
                              ("l", "l", "l", "l", "l", "p{4.5cm}"))]
    derived = [(f, s) for s in system.subsystems() for f in s.memory.values() if f.derived]
    for f, s in derived:
        out.append(Paragraph((code(f"{s.key}.{f.name}"), text(" = "), text(str(f.init)),
                              text(f" = {f.derived}."))))
    travel = _travel_rows(system)
    if travel:
        out.append(Paragraph((text("Travel per step at the assumed speeds:"),)))
        out.append(Table(("Assumption", "Meaning", "Speed", "Per step of", "Step", "Travel"),
                         tuple(travel), ("l", "p{4.5cm}", "l", "l", "l", "l")))
    return out
