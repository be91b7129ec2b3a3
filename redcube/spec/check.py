"""What can be proven about a built System: FSM selection, reachability, endings, time steps.

For every subsystem the initial conditions of its behaviours must be mutually exclusive and
together exhaustive: the interpreter relies on exactly one holding whenever it selects. The
SMT solver decides it exactly (see `redcube.expr.proofs`), over every value the types allow,
with the memory that nothing writes fixed at its initial value; a failure prints the
situation the solver found, and a question it cannot answer within the time limit is a
warning that says so.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import z3

from redcube.errors import Diagnostic, Location
from redcube.expr.bound import Ref, Var
from redcube.expr.parse import Node
from redcube.expr.proofs import (
    Atom,
    Budget,
    Prover,
    Selection,
    Unknown,
    atoms_of,
    check_selection,
    constants_read,
    satisfiable,
    time_limit_s,
)
from redcube.expr.smt import SUPPORTED, value_text
from redcube.spec import ir
from redcube.spec.types import ValueType


def written_memory(sub: ir.Subsystem) -> set[str]:
    """Memory fields some transition function of the subsystem writes."""
    return set().union(*(b.writes_memory() for b in sub.behaviours.values()))


def constant_memory(sub: ir.Subsystem) -> dict[str, Any]:
    """Memory fields that no behaviour writes keep their initial value, whatever their type."""
    written = written_memory(sub)
    return {n: f.init for n, f in sub.memory.items() if n not in written}


def check_system(
    system: ir.System, proof_timeout: float | None = None
) -> tuple[list[Diagnostic], list[ir.Fact]]:
    """Diagnostics and derived facts for a System whose parts all built; each subsystem's
    proofs get `proof_timeout` seconds (default: the `redcube.expr.proofs.time_limit` in
    force)."""
    diagnostics: list[Diagnostic] = []
    facts = [ir.Fact(f) for f in (*time_facts(system), *plant_facts(system))]
    for sub in system.subsystems():
        d, f = check_subsystem(sub, system.file, proof_timeout)
        diagnostics += d
        facts += f
    diagnostics += property_problems(system)
    return diagnostics, facts


def property_problems(system: ir.System) -> list[Diagnostic]:
    """The spec's properties must parse and name what exists (redcube check decides them)."""
    from redcube.check.props import parse_property
    from redcube.expr.parse import ExprError

    out = []
    for p in system.properties:
        try:
            parse_property(p.text, system)
        except ExprError as exc:
            where = p.location or Location(system.file)
            out.append(Diagnostic(where, f"property {p.name}: {exc.message}", hint=exc.hint))
    return out


def _limit_hint(seconds: float) -> str:
    return (
        f"the solver had {seconds:g} s for this subsystem's proofs; give it longer with "
        "--proof-timeout SECONDS, or simplify the conditions"
    )


def check_subsystem(
    sub: ir.Subsystem, file: str, proof_timeout: float | None = None
) -> tuple[list[Diagnostic], list[ir.Fact]]:
    diagnostics: list[Diagnostic] = []
    facts: list[ir.Fact] = []
    behaviours = list(sub.behaviours.values())
    if not behaviours:
        return diagnostics, facts
    seconds = time_limit_s() if proof_timeout is None else proof_timeout
    where = sub.location or Location(file)
    fixed = constant_memory(sub)
    constants = {
        n: (v, sub.memory[n].vtype)
        for n, v in fixed.items()
        if sub.memory[n].vtype.kind in SUPPORTED
    }
    prover = Prover(Budget(seconds), constants, sub.period_ms)
    initials = [b.initial for b in behaviours]
    verdict = check_selection(prover, initials)
    names = ", ".join(b.name for b in behaviours)
    if verdict.proven:
        facts.append(
            ir.Fact(
                f"initial conditions of {names} are mutually exclusive and exhaustive "
                f"({_proven_over(verdict.atoms, constants_read(initials, constants), fixed)})",
                sub.key,
            )
        )
    else:
        diagnostics += _selection_failures(sub, verdict, behaviours, where, prover, seconds)
    diagnostics += _reachability(sub, behaviours, prover, fixed, seconds)
    for b in behaviours:
        diagnostics += _ending(sub, b, behaviours, prover, facts, seconds)
    return diagnostics, facts


def _proven_over(atoms: list[Atom], consts: list[str], fixed: dict[str, Any]) -> str:
    over = ", ".join(a.label for a in atoms)
    never = f"memory never written: {_constants_text(consts, fixed)}" if consts else ""
    if not over:
        return f"proven; they read only {never}" if never else "proven: they read nothing"
    return f"proven for all values of {over}" + (f"; {never}" if never else "")


def _constants_text(names: list[str], fixed: dict[str, Any]) -> str:
    return ", ".join(f"{n} = {value_text(fixed[n])}" for n in names)


def _when(
    situation: str, nodes: list[Node], prover: Prover, fixed: dict[str, Any], always: str
) -> str:
    """'when SITUATION', with the constants the conditions read: 'when x = 1 (memory never
    written: high = 21)'; `always` when the situation names nothing."""
    consts = constants_read(nodes, prover.constants)
    tail = f" (memory never written: {_constants_text(consts, fixed)})" if consts else ""
    return (f"when {situation}" if situation else always) + tail


def _selection_failures(
    sub: ir.Subsystem,
    verdict: Selection,
    behaviours: list[ir.Behaviour],
    where: Location,
    prover: Prover,
    seconds: float,
) -> list[Diagnostic]:
    out = []
    fixed = constant_memory(sub)
    initials = [b.initial for b in behaviours]
    if isinstance(verdict.overlap, Unknown):
        out.append(
            Diagnostic(
                where,
                f"not provable: whether the initial conditions in {sub.key} are mutually "
                f"exclusive: {verdict.overlap.reason}",
                "warning",
                _limit_hint(seconds),
            )
        )
    elif verdict.overlap is not None:
        situation, holding = verdict.overlap
        both = " and ".join(behaviours[i].name for i in holding)
        loc = behaviours[holding[1]].initial_location or where
        involved = [behaviours[i].initial for i in holding]
        out.append(
            Diagnostic(
                loc,
                f"initial conditions of {both} in {sub.key} are not mutually exclusive: "
                f"{'both' if len(holding) == 2 else 'all'} hold "
                f"{_when(situation.text(), involved, prover, fixed, 'in every situation')}",
                "error",
                "make the conditions exclude each other, e.g. add the negation of one to the other",
            )
        )
    if isinstance(verdict.gap, Unknown):
        out.append(
            Diagnostic(
                where,
                f"not provable: whether the initial conditions in {sub.key} are exhaustive: "
                f"{verdict.gap.reason}",
                "warning",
                _limit_hint(seconds),
            )
        )
    elif verdict.gap is not None:
        out.append(
            Diagnostic(
                where,
                f"initial conditions in {sub.key} are not exhaustive: none of "
                f"{', '.join(b.name for b in behaviours)} holds "
                f"{_when(verdict.gap.text(), initials, prover, fixed, 'in any situation')}",
                "error",
                "add a behaviour (e.g. Idle) whose initial condition covers that case",
            )
        )
    return out


def _reachability(
    sub: ir.Subsystem,
    behaviours: list[ir.Behaviour],
    prover: Prover,
    fixed: dict[str, Any],
    seconds: float,
) -> list[Diagnostic]:
    out = []
    for b in behaviours:
        found = satisfiable(prover, b.initial)
        where = b.initial_location or Location("")
        if isinstance(found, Unknown):
            out.append(
                Diagnostic(
                    where,
                    f"not provable: whether behaviour {b.name} of {sub.key} is reachable: "
                    f"{found.reason}",
                    "warning",
                    _limit_hint(seconds),
                )
            )
        elif found is False:
            consts = constants_read([b.initial], prover.constants)
            out.append(
                Diagnostic(
                    where,
                    f"behaviour {b.name} of {sub.key} is unreachable: "
                    "its initial condition never holds"
                    + (
                        f" (memory that no behaviour writes: {_constants_text(consts, fixed)})"
                        if consts
                        else ""
                    ),
                    "warning",
                )
            )
    return out


def _ending(
    sub: ir.Subsystem,
    b: ir.Behaviour,
    behaviours: list[ir.Behaviour],
    prover: Prover,
    facts: list[ir.Fact],
    seconds: float,
) -> list[Diagnostic]:
    """Warn when, selected in some situation, a behaviour can never make its terminal
    condition true: whatever its steps compute, read and count (see `_Step`)."""
    step = _Step(sub, b, prover)
    selected = prover.formula(b.initial)
    cannot_end = step.never(b.terminal)
    query = z3.And(selected, cannot_end)
    found = prover.check(query)
    where = b.terminal_location or Location("")
    if isinstance(found, Unknown):
        return [
            Diagnostic(
                where,
                f"not provable: whether behaviour {b.name} of {sub.key} can end: {found.reason}",
                "warning",
                _limit_hint(seconds),
            )
        ]
    if found is None:
        return []
    if len(behaviours) == 1:
        facts.append(ir.Fact(f"{b.name} is its only behaviour and runs forever", sub.key))
        return []
    frozen = [
        a for a in atoms_of([b.initial, b.terminal], prover.constants) if a.key[1] in step.frozen
    ]
    situation, _ = prover.situation([query], [b.initial, b.terminal], found, frozen)
    return [
        Diagnostic(
            where,
            f"behaviour {b.name} of {sub.key} can never end: selected when "
            f"{situation.text() or 'any situation'}, its terminal condition cannot hold, "
            f"since {step.reason(b.terminal)}",
            "warning",
            "write the memory the terminal condition tests, or test something that changes",
        )
    ]


class _Step:
    """What the terminal condition of a behaviour can see after any of its steps.

    Memory the behaviour does not write keeps the value it had when the behaviour was
    selected (the selection's own constants); memory it writes is what its transition
    functions assign — a literal exactly, a copy the value copied, a block's result any
    value of its type — each under its `when`, which may be true or false; before the step
    that memory may hold any value of its type. Inputs, `new()`, block results, `t` and
    `steps` (at least 1) may be anything. A terminal condition that is false for all of
    these is false after every step the behaviour can make.
    """

    def __init__(self, sub: ir.Subsystem, b: ir.Behaviour, prover: Prover) -> None:
        self.sub, self.b, self.prover = sub, b, prover
        self.written = b.writes_memory()
        self.frozen = {n for n in sub.memory if n not in self.written and n not in prover.constants}
        self.bound: list[z3.ExprRef] = []  # the constants the terminal side quantifies over
        self.domain: list[z3.BoolRef] = []
        self.copies: dict[tuple[str, ValueType], z3.ExprRef] = {}
        self.post = self._post_memory()

    def copy(self, name: str, vtype: ValueType) -> z3.ExprRef:
        key = (name, vtype)
        if key not in self.copies:
            term = self.prover.vocab.fresh(name, vtype)
            self.copies[key] = term
            self.bound.append(term)
            ctx = self.prover.vocab.ctx
            if name == "steps":
                self.domain.append(term >= 1)
            elif name == "t":
                n = self.prover.vocab.fresh("t_periods", ValueType("int"))
                self.bound.append(n)
                period = Fraction(self.sub.period_ms, 1000)
                self.domain += [n >= 0, term == z3.ToReal(n) * z3.RealVal(period, ctx)]
        return self.copies[key]

    def pre(self, ref: Ref) -> z3.ExprRef | None:
        """A name as the step reads it (None: not one the solver can represent)."""
        vtype = ref.vtype
        if ref.kind == "memory":
            vtype = self.sub.memory[ref.name].vtype
            if vtype.kind not in SUPPORTED:
                return None
            if ref.name in self.prover.constants:
                value, vt = self.prover.constants[ref.name]
                return self.prover.vocab.value(vt, value)
            if ref.name in self.frozen:
                return self.prover.vocab.term(("var", ref.name), vtype)
            return self.copy(f"{ref.name}.before", vtype)
        if vtype.kind not in SUPPORTED or (vtype.kind == "enum" and not vtype.values):
            return None
        return self.copy(ref.dotted if ref.kind != "local" else f"{ref.name}.result", vtype)

    def _post_memory(self) -> dict[str, z3.ExprRef]:
        post: dict[str, z3.ExprRef] = {}
        for name in self.written:
            vtype = self.sub.memory[name].vtype
            if vtype.kind in SUPPORTED:
                post[name] = self.copy(f"{name}.before", vtype)
        for tr in self.b.transitions:
            if tr.target != "memory":
                continue
            when = self._when(tr)
            for name, source in tr.assigns.items():
                if name not in post:
                    continue
                vtype = self.sub.memory[name].vtype
                value = self._source(source, vtype)
                post[name] = value if when is None else z3.If(when, value, post[name])
        return post

    def _source(self, source: ir.Source, vtype: ValueType) -> z3.ExprRef:
        if isinstance(source, ir.Constant):
            return self.prover.vocab.value(vtype, source.value)
        ref = (
            source
            if source.vtype.kind in SUPPORTED
            else Ref(source.kind, source.name, source.field, vtype)
        )
        if ref.kind == "local" and (ref.vtype.kind == "enum" and not ref.vtype.values):
            ref = Ref(ref.kind, ref.name, ref.field, vtype)
        term = self.pre(ref)
        if term is None:
            return self.copy(f"{source.dotted}.value", vtype)
        if vtype.kind == "float" and z3.is_int(term):
            return z3.ToReal(term)
        return term

    def _when(self, tr: ir.Transition) -> z3.BoolRef | None:
        if tr.when is None:
            return None
        try:
            return self._encode(tr.when, after=False)
        except TypeError:
            return self.copy(f"when.{id(tr)}", ValueType("bool"))

    def _encode(self, node: Any, after: bool) -> z3.BoolRef:
        from redcube.expr.smt import encode

        def resolve(v: Var) -> z3.ExprRef | None:
            if after and v.ref.kind == "memory" and v.ref.name in self.post:
                return self.post[v.ref.name]
            term = self.pre(v.ref)
            if term is None:
                raise TypeError(v.ref.dotted)
            return term

        def resolve_new(buffer: str) -> z3.BoolRef:
            return self.copy(f"new({buffer})", ValueType("bool"))

        return encode(node, self.prover.vocab, resolve, resolve_new)

    def never(self, terminal: Any) -> z3.BoolRef:
        """The formula: whatever the step, the terminal condition is false after it."""
        after = self._encode(terminal, after=True)
        body = z3.Implies(z3.And(*self.domain), z3.Not(after)) if self.domain else z3.Not(after)
        return z3.ForAll(self.bound, body) if self.bound else body

    def reason(self, terminal: Any) -> str:
        reads = {v.ref.name for v in _vars(terminal) if v.ref.kind == "memory"}
        changed = sorted(reads & self.written)
        if not changed:
            return "it does not change what that condition reads"
        return f"no value its steps give {', '.join(changed)} makes it true"


def _vars(node: Any) -> list[Var]:
    from redcube.expr.parse import walk

    return [n for n in walk(node) if isinstance(n, Var)]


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
    elif names and plant.deferred:
        yield (
            f"devices {names} fit plant '{plant.model}' as far as its source says; its "
            f"{plant.deferred} {'run' if ',' in plant.deferred else 'runs'} when the spec "
            "runs (validate runs no code of yours)"
        )
    elif names:
        yield f"devices {names} fit plant '{plant.model}'"
    else:
        yield f"plant '{plant.model}' has no device of this spec"


def time_facts(system: ir.System) -> Iterator[str]:
    subs = system.subsystems()
    steps = ", ".join(f"{s.key} {s.period_ms} ms" for s in subs)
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
            yield f"{control.key} step / {s.key} step = {_ratio_text(ratio)}"
    for first, second in linked_controls(system):
        ratio = Fraction(first.period_ms, second.period_ms)
        yield (
            f"{first.key} step / {second.key} step = {_ratio_text(ratio)} "
            "(agents linked by buffers)"
        )
    for s in subs:
        for f in s.memory.values():
            if f.derived:
                yield f"{s.key}.{f.name} = {f.init} = {f.derived}"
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


def _ratio_text(ratio: Fraction) -> str:
    if ratio.denominator == 1:
        return str(ratio.numerator)
    return f"{ratio.numerator}/{ratio.denominator}"


def inter_agent_buffers(system: ir.System) -> list[tuple[ir.Subsystem, ir.Buffer]]:
    """The system's inter-agent buffers, each once: (the sending subsystem, its output
    buffer), in the order of the agents and their subsystems."""
    return [
        (s, b)
        for s in system.subsystems()
        for b in s.outputs.values()
        if b.peer_agent is not None and b.peer_agent != s.agent
    ]


def buffer_line(sub: ir.Subsystem, buf: ir.Buffer) -> str:
    """One inter-agent buffer as validate prints it: `a1.c.out_x -> a2.c.in_x (n: int)`."""
    fields = ", ".join(f"{n}: {f.vtype}" for n, f in buf.fields.items())
    return f"{sub.key}.{buf.name} -> {buf.peer_key}.{buf.peer_buffer} ({fields})"


def linked_controls(system: ir.System) -> list[tuple[ir.Subsystem, ir.Subsystem]]:
    """Pairs of control subsystems of different agents that a buffer connects, each once."""
    seen: dict[frozenset[str], tuple[ir.Subsystem, ir.Subsystem]] = {}
    for s, b in inter_agent_buffers(system):
        assert b.peer_key is not None
        pair = frozenset((s.key, b.peer_key))
        if pair not in seen:
            first, second = sorted((s, system.subsystem(b.peer_key)), key=_order(system))
            seen[pair] = (first, second)
    return list(seen.values())


def _order(system: ir.System) -> Any:
    keys = [s.key for s in system.subsystems()]
    return lambda s: keys.index(s.key)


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
