"""What can be proven about a built System: FSM selection, reachability, endings, time steps.

For every subsystem the initial conditions of its behaviours must be mutually exclusive and
together exhaustive: the interpreter relies on exactly one holding whenever it selects. This
is proven by enumeration (see `redcube.expr.analysis`); a failure prints a counterexample.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

from redcube.errors import Diagnostic, Location
from redcube.expr import analysis
from redcube.expr.analysis import Atom
from redcube.spec import ir


def constant_memory(sub: ir.Subsystem) -> dict[str, Any]:
    """Finite-domain memory fields that no behaviour writes keep their initial value."""
    written = (
        set().union(*(b.writes_memory() for b in sub.behaviours.values()))
        if sub.behaviours
        else set()
    )
    return {n: f.init for n, f in sub.memory.items() if n not in written and f.vtype.is_finite}


def check_system(system: ir.System) -> tuple[list[Diagnostic], list[str]]:
    """Diagnostics and derived facts for a System whose parts all built."""
    diagnostics: list[Diagnostic] = []
    facts: list[str] = list(time_facts(system))
    facts += plant_facts(system)
    for sub in system.subsystems():
        d, f = check_subsystem(sub, system.file)
        diagnostics += d
        facts += f
    return diagnostics, facts


def check_subsystem(sub: ir.Subsystem, file: str) -> tuple[list[Diagnostic], list[str]]:
    diagnostics: list[Diagnostic] = []
    facts: list[str] = []
    behaviours = list(sub.behaviours.values())
    if not behaviours:
        return diagnostics, facts
    where = sub.location or Location(file)
    fixed = constant_memory(sub)
    verdict = analysis.check_selection([b.initial for b in behaviours], fixed)
    names = ", ".join(b.name for b in behaviours)
    if verdict.too_many:
        diagnostics.append(
            Diagnostic(
                where,
                f"{sub.name}: too many atoms to prove that exactly one initial "
                f"condition holds (over {analysis.MAX_ASSIGNMENTS} assignments)",
                "warning",
            )
        )
    elif verdict.proven:
        over = ", ".join(a.label for a in verdict.atoms) or "no atoms"
        plural = "s" * (verdict.checked != 1)
        facts.append(
            f"{sub.name}: initial conditions of {names} are mutually exclusive and exhaustive "
            f"(proven over {verdict.checked} assignment{plural} of {over})"
        )
    else:
        diagnostics += _selection_failures(sub, verdict, behaviours, where)
    diagnostics += _reachability(sub, behaviours, fixed)
    for b in behaviours:
        diagnostics += _ending(sub, b, fixed, behaviours, facts)
    return diagnostics, facts


def _selection_failures(
    sub: ir.Subsystem,
    verdict: analysis.SelectionVerdict,
    behaviours: list[ir.Behaviour],
    where: Location,
) -> list[Diagnostic]:
    out = []
    maybe = (
        "; redcube cannot tell whether that situation can occur, since it does not decide "
        "comparisons between two numeric names by value: check it by hand"
    )
    if verdict.overlap is not None:
        env, holding = verdict.overlap
        certain = verdict.overlap_certain
        both = " and ".join(behaviours[i].name for i in holding)
        loc = behaviours[holding[1]].initial_location or where
        out.append(
            Diagnostic(
                loc,
                f"{'' if certain else 'not provable: '}initial conditions of {both} in {sub.name} "
                f"are not mutually exclusive: both hold when "
                f"{analysis.describe(env, verdict.atoms)}",
                "error" if certain else "warning",
                "make the conditions exclude each other, e.g. add the negation of one to the other"
                + ("" if certain else maybe),
            )
        )
    if verdict.gap is not None:
        certain = verdict.gap_certain
        out.append(
            Diagnostic(
                where,
                f"{'' if certain else 'not provable: '}initial conditions in {sub.name} are not "
                f"exhaustive: none of {', '.join(b.name for b in behaviours)} holds when "
                f"{analysis.describe(verdict.gap, verdict.atoms) or 'any situation'}",
                "error" if certain else "warning",
                "add a behaviour (e.g. Idle) whose initial condition covers that case"
                + ("" if certain else maybe),
            )
        )
    return out


def _reachability(
    sub: ir.Subsystem, behaviours: list[ir.Behaviour], fixed: dict[str, Any]
) -> list[Diagnostic]:
    out = []
    for b in behaviours:
        if analysis.satisfiable(b.initial, fixed) is False:
            consts = ", ".join(f"{k} = {analysis.value_text(v)}" for k, v in fixed.items())
            out.append(
                Diagnostic(
                    b.initial_location or Location(""),
                    f"behaviour {b.name} of {sub.name} is unreachable: "
                    "its initial condition never holds"
                    + (f" (memory that no behaviour writes: {consts})" if consts else ""),
                    "warning",
                )
            )
    return out


def _ending(
    sub: ir.Subsystem,
    b: ir.Behaviour,
    fixed: dict[str, Any],
    behaviours: list[ir.Behaviour],
    facts: list[str],
) -> list[Diagnostic]:
    """Warn when, selected in some situation, a behaviour can never make its terminal condition
    true."""
    written = b.writes_memory()
    frozen_names = {n for n, f in sub.memory.items() if n not in written}
    atoms = analysis.atoms_of([b.initial, b.terminal], fixed)
    if analysis.count(atoms) > analysis.MAX_ASSIGNMENTS:
        return []
    frozen = [a for a in atoms if a.key[0] == "var" and a.key[1] in frozen_names]
    for env in analysis.assignments(frozen + [a for a in atoms if a not in frozen]):
        if not analysis.evaluate(b.initial, env):
            continue
        if not _can_end(b, atoms, frozen, env):
            if len(behaviours) == 1:
                facts.append(f"{sub.name}: {b.name} is its only behaviour and runs forever")
                return []
            situation = analysis.describe(env, frozen) if frozen else "any situation"
            return [
                Diagnostic(
                    b.terminal_location or Location(""),
                    f"behaviour {b.name} of {sub.name} can never end: selected when {situation}, "
                    "its terminal condition cannot hold, since it does not change what that "
                    "condition reads",
                    "warning",
                    "write the memory the terminal condition tests, or test something that changes",
                )
            ]
    return []


def _can_end(b: ir.Behaviour, atoms: list[Atom], frozen: list[Atom], env: dict) -> bool:
    free = [a for a in atoms if a not in frozen]
    base = {a.key: env[a.key] for a in frozen}
    for values in analysis.assignments(free):
        if analysis.evaluate(b.terminal, {**base, **values}):
            return True
    return False


def plant_facts(system: ir.System) -> Iterator[str]:
    """What the run will drive the devices with."""
    plant, names = system.plant, ", ".join(system.devices)
    if plant is None:
        return
    if plant.implicit:
        yield (
            f"devices {names} run on the scripted plant (the spec names no plant): every "
            "receptor channel holds its type's default"
        )
    elif names:
        yield f"devices {names} fit plant '{plant.model}'"
    else:
        yield f"plant '{plant.model}' has no device of this spec"


def time_facts(system: ir.System) -> Iterator[str]:
    subs = system.subsystems()
    steps = ", ".join(f"{s.name} {s.period_ms} ms" for s in subs)
    devices = ", ".join(f"{d.name} {d.period_ms} ms" for d in system.devices.values())
    yield f"time: base step {system.base_step_ms} ms; {steps}" + (
        f"; devices {devices}" if devices else ""
    )
    for agent in system.agents.values():
        control = agent.control
        if control is None:
            continue
        for s in agent.subsystems.values():
            if s is control:
                continue
            ratio = Fraction(control.period_ms, s.period_ms)
            text = (
                str(ratio.numerator)
                if ratio.denominator == 1
                else f"{ratio.numerator}/{ratio.denominator}"
            )
            yield f"{control.name} step / {s.name} step = {text}"
    for s in subs:
        for f in s.memory.values():
            if f.derived:
                yield f"{s.name}.{f.name} = {f.init} = {f.derived}"
    for a in system.assumptions.values():
        for name in a.travel_per_step:
            period = _period(system, name)
            if period is None:
                continue
            travel = a.value * period / 1000.0
            unit = (a.unit or "").split("/")[0] or "units"
            yield (
                f"{a.name} = {a.value:g} {a.unit or ''}: {_length(travel, unit)} per {name} step "
                f"({period} ms)"
            )


def _period(system: ir.System, name: str) -> int | None:
    try:
        return system.subsystem(name).period_ms
    except KeyError:
        d = system.devices.get(name)
        return d.period_ms if d else None


def _length(value: float, unit: str) -> str:
    if unit == "m":
        mm = round(value * 1000.0, 9)  # 29.999999999999996 mm is 3 cm
        if mm >= 10 and math.isclose(mm % 10, 0, abs_tol=1e-9):
            return f"{mm / 10:g} cm"
        return f"{mm:g} mm"
    return f"{value:g} {unit}"
