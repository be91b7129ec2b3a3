"""The whole system as a transition system for the SMT solver: one step per tick that counts.

The state after each tick (docs/semantics.md, "One tick, in order") is a set of z3
constants: every memory field of a tracked type (bool, enum, int, float; a field no
transition function writes is its initial value), each subsystem's active behaviour (or
none) and its steps, every input buffer's tracked fields, whether it was ever written and
whether it is fresh, what each real effector was last commanded, and the tick. A step of
the model is a tick at which something is due; ticks between them change nothing. Within
it, exactly as the interpreter does: due devices are sensed (any value of each channel's
type, the same for every reader), due subsystems select (exactly one initial condition
must hold — a run where none or several hold stops, and so does the model's), count,
compute their transition functions from the state after sensing (literals and copies
exactly; a block's results any value of their types, within its `ensures` contract when it
declares one), evaluate their terminal conditions on the next memory, then all commit
together: memory, steps, consumed freshness, deliveries, commands.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import z3

from redcube.check.props import NONE, TRACKED, behaviours_type, parse_contract
from redcube.errors import Diagnostic, Location
from redcube.expr.bound import Ref, Var
from redcube.expr.parse import ExprError, Node
from redcube.expr.smt import Vocabulary, encode
from redcube.spec import ir
from redcube.spec.types import ValueType
from redcube.spec.types import default as type_default

State = dict[tuple, z3.ExprRef]


def tracked(vtype: ValueType) -> bool:
    return vtype.kind in TRACKED and not (vtype.kind == "enum" and not vtype.values)


def default(vtype: ValueType) -> Any:
    """A tracked channel's value before its device gives one: its type's default."""
    return type_default(vtype)


@dataclass
class Step:
    """What the model records of one step, for the counterexample's table and scenario."""

    tick: int | z3.ExprRef
    due: list[str]
    behaviour: dict[str, z3.ExprRef] = field(default_factory=dict)
    sensed: dict[tuple[str, str], z3.ExprRef] = field(default_factory=dict)


class SystemModel:
    """A System's transition relation, unrolled on demand; all terms in one vocabulary."""

    def __init__(self, system: ir.System, vocab: Vocabulary | None = None) -> None:
        self.system = system
        self.vocab = vocab or Vocabulary()
        self.base = system.base_step_ms
        self.subs = sorted(system.subsystems(), key=lambda s: s.key)
        self.every = {s.key: s.period_ms // self.base for s in self.subs}
        self.sensors = [
            (d.name, d.period_ms // self.base, self._readers(d.name))
            for d in system.devices.values()
            if self._readers(d.name)
        ]
        period = math.lcm(*self.every.values(), *(e for _, e, _ in self.sensors))
        self.hyper = period
        self.events = [
            t
            for t in range(period)
            if any(t % e == 0 for e in self.every.values())
            or any(t % e == 0 for _, e, _ in self.sensors)
        ]
        self.written = {
            s.key: set().union(*(b.writes_memory() for b in s.behaviours.values()))
            for s in self.subs
        }
        self.btype = {s.key: behaviours_type(s) for s in self.subs}
        self.contracts: dict[tuple[str, str, str], Node] = {}
        self.problems: list[Diagnostic] = []
        self.local_types = {
            (s.key, b.name): self._local_types(b) for s in self.subs for b in s.behaviours.values()
        }
        self._bind_contracts()

    # -- structure ---------------------------------------------------------------------
    def _readers(self, device: str) -> list[tuple[str, str]]:
        return [
            (s.key, b.name)
            for s in self.system.subsystems()
            for b in s.inputs.values()
            if b.peer_buffer is None and b.peer == device
        ]

    def _local_types(self, b: ir.Behaviour) -> dict[str, ValueType]:
        """Each block result's type; an enum result takes the values of where it goes."""
        out: dict[str, ValueType] = {}
        for tr in b.transitions:
            for use in tr.blocks:
                for port, local in use.outputs.items():
                    if use.decl is not None:
                        out[local] = use.decl.writes[port]
        sub = next(s for s in self.subs if b.name in s.behaviours and s.behaviours[b.name] is b)
        for tr in b.transitions:
            fields = sub.memory if tr.target == "memory" else sub.outputs[tr.target].fields
            for name, src in tr.assigns.items():
                if isinstance(src, Ref) and src.kind == "local" and src.name in out:
                    declared = out[src.name]
                    target = fields[name].vtype
                    if declared.kind == "enum" and not declared.values and target.kind == "enum":
                        out[src.name] = target
        return out

    def _bind_contracts(self) -> None:
        """Each block's `ensures`, bound to what its ports carry here."""
        for s in self.subs:
            for b in s.behaviours.values():
                types = self.local_types[(s.key, b.name)]
                for tr in b.transitions:
                    for use in tr.blocks:
                        text = getattr(use.decl, "ensures", None) if use.decl else None
                        if not text:
                            continue
                        ports: dict[str, ValueType] = {}
                        for port, ref in use.inputs.items():
                            vt = ref.vtype
                            if ref.kind == "local" and ref.name in types:
                                vt = types[ref.name]
                            ports[port] = vt
                        for port, local in use.outputs.items():
                            ports[port] = types.get(local, use.decl.writes[port])  # type: ignore[union-attr]
                        try:
                            node = parse_contract(text, ports, dict(use.params))
                        except ExprError as exc:
                            self.problems.append(
                                Diagnostic(
                                    use.location or Location(self.system.file),
                                    f"the contract of block '{use.id}' ({use.call}), "
                                    f"ensures: {text!r}, does not check: {exc.message}",
                                    hint=exc.hint,
                                )
                            )
                            continue
                        self.contracts[(s.key, b.name, use.id)] = node

    # -- states --------------------------------------------------------------------------
    def state(self, k: int | str) -> State:
        """Fresh constants for the state after `k` steps."""
        v, st = self.vocab, {}
        for s in self.subs:
            for name, f in s.memory.items():
                if not tracked(f.vtype):
                    continue
                if name in self.written[s.key]:
                    st[("mem", s.key, name)] = v.const(f"{k}:{s.key}.{name}", f.vtype)
                else:
                    st[("mem", s.key, name)] = v.value(f.vtype, f.init)
            st[("act", s.key)] = v.const(f"{k}:{s.key}.active", self.btype[s.key])
            st[("steps", s.key)] = v.const(f"{k}:{s.key}.steps", ValueType("int"))
            for bname, buf in s.inputs.items():
                st[("has", s.key, bname)] = v.const(
                    f"{k}:{s.key}.{bname}.written", ValueType("bool")
                )
                st[("fresh", s.key, bname)] = v.const(
                    f"{k}:new({s.key}.{bname})", ValueType("bool")
                )
                for fname, f in buf.fields.items():
                    if tracked(f.vtype):
                        st[("inp", s.key, bname, fname)] = v.const(
                            f"{k}:{s.key}.{bname}.{fname}", f.vtype
                        )
        for d in self.system.devices.values():
            for ch, f in d.inputs.items():
                if tracked(f.vtype):
                    st[("dev", d.name, ch)] = v.const(f"{k}:{d.name}.{ch}", f.vtype)
        st[("tick",)] = z3.Int(f"{k}:tick", v.ctx)
        return st

    def initial(self, st: State) -> list[z3.BoolRef]:
        v, out = self.vocab, []
        for s in self.subs:
            for name, f in s.memory.items():
                if tracked(f.vtype) and name in self.written[s.key]:
                    out.append(st[("mem", s.key, name)] == v.value(f.vtype, f.init))
            out.append(st[("act", s.key)] == v.value(self.btype[s.key], NONE))
            out.append(st[("steps", s.key)] == 0)
            for bname in s.inputs:
                out += [z3.Not(st[("has", s.key, bname)]), z3.Not(st[("fresh", s.key, bname)])]
        for d in self.system.devices.values():
            for ch, f in d.inputs.items():
                if tracked(f.vtype):
                    out.append(st[("dev", d.name, ch)] == v.value(f.vtype, default(f.vtype)))
        out.append(st[("tick",)] == 0)
        return out

    def invariants(self, st: State, phase: int) -> list[z3.BoolRef]:
        """What holds of every reachable state, by construction (for induction)."""
        v, out = self.vocab, []
        tick = st[("tick",)]
        q = z3.Int(f"q!{id(st)}", v.ctx)
        out += [q >= 0, tick == q * self.hyper + self.events[phase]]
        for s in self.subs:
            none = v.value(self.btype[s.key], NONE)
            out.append(st[("steps", s.key)] >= 0)
            out.append(z3.Implies(st[("act", s.key)] != none, st[("steps", s.key)] >= 1))
            for bname in s.inputs:
                out.append(z3.Implies(st[("fresh", s.key, bname)], st[("has", s.key, bname)]))
        return out

    # -- one step ------------------------------------------------------------------------
    def gap(self, phase: int) -> int:
        n = len(self.events)
        nxt = self.events[(phase + 1) % n] + (self.hyper if phase + 1 == n else 0)
        return nxt - self.events[phase]

    def step(
        self, pre: State, post: State, phase: int, k: int | str
    ) -> tuple[list[z3.BoolRef], Step]:
        """The constraints of one step from `pre` (at tick ≡ events[phase]) to `post`."""
        v = self.vocab
        tick = self.events[phase]
        cons: list[z3.BoolRef] = []
        due = [s for s in self.subs if tick % self.every[s.key] == 0]
        record = Step(pre[("tick",)], [s.key for s in due])
        mid = dict(pre)
        for device, every, readers in self.sensors:
            if tick % every:
                continue
            d = self.system.devices[device]
            for ch, f in d.outputs.items():
                if tracked(f.vtype):
                    term = v.const(f"{k}:sense:{device}.{ch}", f.vtype)
                    record.sensed[(device, ch)] = term
                    for sub, buf in readers:
                        mid[("inp", sub, buf, ch)] = term
            for sub, buf in readers:
                mid[("has", sub, buf)] = z3.BoolVal(True, v.ctx)
                mid[("fresh", sub, buf)] = z3.BoolVal(True, v.ctx)
        nxt = dict(mid)
        t = z3.ToReal(pre[("tick",)]) * z3.RealVal(Fraction(self.base, 1000), v.ctx)
        deliveries: list[tuple[ir.Subsystem, str, z3.BoolRef, dict[str, z3.ExprRef]]] = []
        for s in due:
            c, outs = self._sub_step(s, mid, nxt, t, k, record)
            cons += c
            deliveries += outs
        for s, buf_name, written, values in deliveries:
            buf = s.outputs[buf_name]
            if buf.peer_is_device:
                for ch, term in values.items():
                    key = ("dev", buf.peer, ch)
                    if key in nxt:
                        nxt[key] = z3.If(written, term, nxt[key])
                continue
            peer, pbuf = buf.peer_key, buf.peer_buffer  # by key: between agents too
            for fname, term in values.items():
                key = ("inp", peer, pbuf, fname)
                if key in nxt:
                    nxt[key] = z3.If(written, term, nxt[key])
            nxt[("has", peer, pbuf)] = z3.Or(written, nxt[("has", peer, pbuf)])
            nxt[("fresh", peer, pbuf)] = z3.Or(written, nxt[("fresh", peer, pbuf)])
        nxt[("tick",)] = pre[("tick",)] + self.gap(phase)
        for key, term in post.items():
            if z3.is_const(term) and term.decl().kind() == z3.Z3_OP_UNINTERPRETED:
                cons.append(term == nxt[key])
        return cons, record

    def _sub_step(
        self, s: ir.Subsystem, mid: State, nxt: State, t: z3.ExprRef, k: int | str, record: Step
    ) -> tuple[list[z3.BoolRef], list]:
        v = self.vocab
        bt = self.btype[s.key]
        none = v.value(bt, NONE)
        act = mid[("act", s.key)]
        selecting = act == none
        steps_pre = mid[("steps", s.key)]
        behaviours = list(s.behaviours.values())
        cons: list[z3.BoolRef] = []
        memory = {n: mid[("mem", s.key, n)] for n, f in s.memory.items() if tracked(f.vtype)}
        inits = [self.encode(b.initial, s, mid, memory, {}, steps_pre, t) for b in behaviours]
        cons.append(z3.Implies(selecting, z3.PbEq([(i, 1) for i in inits], 1)))
        chosen: z3.ExprRef = v.value(bt, behaviours[-1].name)
        for b, init in reversed(list(zip(behaviours[:-1], inits[:-1], strict=True))):
            chosen = z3.If(init, v.value(bt, b.name), chosen)
        beh = v.const(f"{k}:{s.key}.behaviour", bt)
        cons += [beh == z3.If(selecting, chosen, act), beh != none]
        record.behaviour[s.key] = beh
        steps_new = z3.If(selecting, 0, steps_pre) + 1
        next_mem = dict(memory)
        ended: z3.BoolRef = z3.BoolVal(False, v.ctx)
        outputs: dict[str, list[tuple[z3.BoolRef, dict[str, z3.ExprRef]]]] = {}
        consumed: dict[str, list[z3.BoolRef]] = {}
        for b in behaviours:
            here = beh == v.value(bt, b.name)
            local = self._locals(s, b, k)
            post = dict(memory)
            for tr in b.transitions:
                when = (
                    self.encode(tr.when, s, mid, memory, local, steps_new, t)
                    if tr.when is not None
                    else None
                )
                for use in tr.blocks:
                    contract = self.contracts.get((s.key, b.name, use.id))
                    if contract is not None:
                        cons.append(
                            z3.Implies(
                                here,
                                self._contract(contract, use, s, mid, memory, local, steps_new, t),
                            )
                        )
                fields = s.memory if tr.target == "memory" else s.outputs[tr.target].fields
                values = {}
                for name, src in tr.assigns.items():
                    vt = fields[name].vtype
                    if not tracked(vt):
                        continue
                    values[name] = self.source(src, vt, s, mid, memory, local, steps_new, t)
                if tr.target == "memory":
                    for name, term in values.items():
                        if name in post:
                            post[name] = term if when is None else z3.If(when, term, post[name])
                else:
                    written = here if when is None else z3.And(here, when)
                    outputs.setdefault(tr.target, []).append((written, values))
            for name in next_mem:
                if post[name] is not memory[name]:
                    next_mem[name] = z3.If(here, post[name], next_mem[name])
            term = self.encode(b.terminal, s, mid, post, {}, steps_new, t)
            ended = z3.If(here, term, ended)
            for buf in b.reads_buffers():
                consumed.setdefault(buf, []).append(here)
        for name, term in next_mem.items():
            if ("mem", s.key, name) in nxt and name in self.written[s.key]:
                nxt[("mem", s.key, name)] = term
        nxt[("act", s.key)] = z3.If(ended, none, beh)
        nxt[("steps", s.key)] = steps_new
        for buf, conds in consumed.items():
            nxt[("fresh", s.key, buf)] = z3.And(z3.Not(z3.Or(*conds)), mid[("fresh", s.key, buf)])
        deliveries = []
        for buf, writers in outputs.items():
            written = z3.Or(*[w for w, _ in writers])
            merged: dict[str, z3.ExprRef] = {}
            for fname in writers[0][1]:
                term = writers[-1][1][fname]
                for w, vals in reversed(writers[:-1]):
                    term = z3.If(w, vals[fname], term)
                merged[fname] = term
            deliveries.append((s, buf, written, merged))
        return cons, deliveries

    def _locals(self, s: ir.Subsystem, b: ir.Behaviour, k: int | str) -> dict[str, z3.ExprRef]:
        out = {}
        for name, vt in self.local_types[(s.key, b.name)].items():
            if tracked(vt):
                out[name] = self.vocab.const(f"{k}:{s.key}.{b.name}.{name}", vt)
        return out

    def _contract(
        self, node: Node, use: ir.BlockUse, s, mid, memory, local, steps, t
    ) -> z3.BoolRef:
        ports: dict[str, z3.ExprRef | None] = {}
        for port, ref in use.inputs.items():
            ports[port] = self.read(ref, s, mid, memory, local, steps, t)
        for port, name in use.outputs.items():
            ports[port] = local.get(name)

        def resolve(var: Var) -> z3.ExprRef:
            term = ports.get(var.ref.name)
            if term is None:
                return self.vocab.fresh(var.ref.name, var.ref.vtype)
            return term

        return encode(node, self.vocab, resolve)

    # -- reading names -------------------------------------------------------------------
    def read(self, ref: Ref, s, mid, memory, local, steps, t) -> z3.ExprRef | None:
        if ref.kind == "memory":
            return memory.get(ref.name)
        if ref.kind == "input":
            return mid.get(("inp", s.key, ref.name, ref.field))
        if ref.kind == "local":
            return local.get(ref.name)
        if ref.name == "steps":
            return steps
        return t

    def source(self, src: ir.Source, vt: ValueType, s, mid, memory, local, steps, t) -> z3.ExprRef:
        if isinstance(src, ir.Constant):
            return self.vocab.value(vt, src.value)
        term = self.read(src, s, mid, memory, local, steps, t)
        if term is None:
            return self.vocab.fresh(src.dotted, vt)
        if vt.kind == "float" and z3.is_int(term):
            return z3.ToReal(term)
        return term

    def encode(self, node: Node, s, mid, memory, local, steps, t) -> z3.BoolRef:
        def resolve(var: Var) -> z3.ExprRef:
            term = self.read(var.ref, s, mid, memory, local, steps, t)
            if term is None:
                return self.vocab.fresh(var.ref.dotted, var.ref.vtype)
            return term

        return encode(node, self.vocab, resolve, lambda buf: mid[("fresh", s.key, buf)])

    def state_term(self, ref: Any, st: State) -> z3.ExprRef:
        """The term of state `st` that a property's name (a bound Ref) stands for."""
        if ref.kind == "memory":  # SUB.FIELD, SUB a key (a2.c in a system of agents)
            sub, _, name = ref.name.rpartition(".")
            return st[("mem", sub, name)]
        if ref.kind == "input":
            sub, _, buf = ref.name.rpartition(".")
            return st[("inp", sub, buf, ref.field)]
        if ref.kind == "device":
            return st[("dev", ref.name, ref.field)]
        if ref.kind == "active":
            return st[("act", ref.name)]
        if ref.kind == "steps":
            return st[("steps", ref.name)]
        return z3.ToReal(st[("tick",)]) * z3.RealVal(Fraction(self.base, 1000), self.vocab.ctx)

    def property_term(self, node: Node, st: State) -> z3.BoolRef:
        """A property (redcube.check.props) in the state `st`."""

        def resolve(var: Var) -> z3.ExprRef:
            return self.state_term(var.ref, st)

        def resolve_new(name: str) -> z3.BoolRef:
            sub, _, buf = name.rpartition(".")
            return st[("fresh", sub, buf)]

        return encode(node, self.vocab, resolve, resolve_new)


def value_of(model: z3.ModelRef, vocab: Vocabulary, term: z3.ExprRef, vtype: ValueType) -> Any:
    return vocab.read(model, term, vtype)


__all__ = ["SystemModel", "State", "Step", "tracked", "default", "value_of", "Mapping"]
