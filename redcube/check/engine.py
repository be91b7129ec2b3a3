"""Deciding a property of the whole system: bounded model checking, then k-induction.

`check_property` unrolls the model (redcube.check.model) from its initial state and asks,
step by step, whether a state that breaks the property is reachable: the first one found
is the shortest counterexample. Between depths it tries to prove the property for every
run by k-induction: from any state (at each phase of the hyperperiod) where the property
has held for k steps and that satisfies the model's invariants, the next step keeps it.
Every solver call has a share of one time budget; what it cannot decide is `unknown`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import z3

from redcube.check.model import State, Step, SystemModel
from redcube.check.props import Property, names_read
from redcube.expr.bound import Ref

DEFAULT_STEPS = 40
DEFAULT_TIMEOUT_S = 30.0


@dataclass
class Counterexample:
    """A run that breaks a property: for each step, its tick, the behaviour of every
    subsystem that stepped, what was sensed, and the property's names after it."""

    base_ms: int
    ticks: list[int]
    behaviours: list[dict[str, str]]
    sensed: list[dict[tuple[str, str], Any]]
    values: list[dict[str, Any]]  # index 0: the initial state

    @property
    def violation_tick(self) -> int | None:
        return self.ticks[-1] if self.ticks else None


@dataclass
class Verdict:
    prop: Property
    status: str  # "holds" | "bounded" | "violated" | "unknown"
    depth: int
    reason: str = ""
    counterexample: Counterexample | None = None
    seconds: float = 0.0
    method: str = ""

    @property
    def text(self) -> str:
        if self.status == "holds":
            return f"holds for every run ({self.method})"
        if self.status == "bounded":
            return f"holds up to {self.depth} steps (not proven beyond: {self.reason})"
        if self.status == "violated":
            n = self.depth
            return f"violated after {n} step{'s' * (n != 1)}"
        return f"unknown: {self.reason}"


@dataclass
class _Budget:
    seconds: float
    start: float = field(default_factory=time.monotonic)

    def ms(self) -> int:
        return max(1, int((self.start + self.seconds - time.monotonic()) * 1000))

    @property
    def expired(self) -> bool:
        return time.monotonic() >= self.start + self.seconds


def label(ref: Ref) -> str:
    if ref.kind == "active":
        return ref.name
    if ref.kind == "input" or ref.kind == "device":
        return f"{ref.name}.{ref.field}"
    if ref.kind == "steps":
        return f"{ref.name}.steps"
    return ref.name


def check_property(
    model: SystemModel,
    prop: Property,
    steps: int = DEFAULT_STEPS,
    timeout_s: float = DEFAULT_TIMEOUT_S,
) -> Verdict:
    budget = _Budget(timeout_s)
    start = time.monotonic()
    bad = prop.bad
    n = len(model.events)
    s = z3.Solver(ctx=model.vocab.ctx)
    states: list[State] = [model.state(0)]
    records: list[Step] = []
    s.add(*model.initial(states[0]))
    next_induction = 1
    reason = "the step limit"
    for k in range(steps + 1):
        s.push()
        s.add(model.property_term(bad, states[k]))
        s.set("timeout", budget.ms())
        result = s.check()
        if result == z3.sat:
            cex = _counterexample(model, prop, s.model(), states, records)
            return Verdict(
                prop, "violated", k, counterexample=cex, seconds=time.monotonic() - start
            )
        s.pop()
        if result == z3.unknown:
            return _unknown(prop, k, budget, s.reason_unknown(), start)
        if k >= next_induction or k == steps:
            proven = _induction(model, bad, max(k, 1), budget)
            if proven is True:
                return Verdict(
                    prop,
                    "holds",
                    k,
                    method=f"{max(k, 1)}-induction",
                    seconds=time.monotonic() - start,
                )
            if proven is None:
                reason = "the time limit"
                return Verdict(prop, "bounded", k, reason, seconds=time.monotonic() - start)
            next_induction *= 2
        if k == steps:
            break
        states.append(model.state(k + 1))
        cons, record = model.step(states[k], states[k + 1], k % n, k)
        records.append(record)
        s.add(*cons)
    return Verdict(
        prop,
        "bounded",
        steps,
        f"{reason}; not {steps}-inductive (give more with --steps)",
        seconds=time.monotonic() - start,
    )


def _unknown(prop: Property, k: int, budget: _Budget, why: str, start: float) -> Verdict:
    if budget.expired or "timeout" in why or "canceled" in why:
        if k > 0:
            return Verdict(
                prop, "bounded", k - 1, "the time limit", seconds=time.monotonic() - start
            )
        return Verdict(
            prop, "unknown", 0, "the time limit ran out", seconds=time.monotonic() - start
        )
    return Verdict(prop, "unknown", k, why, seconds=time.monotonic() - start)


def _induction(model: SystemModel, bad: Any, k: int, budget: _Budget) -> bool | None:
    """True when the property is k-inductive at every phase; None when out of time."""
    n = len(model.events)
    for phase in range(n):
        if budget.expired:
            return None
        s = z3.Solver(ctx=model.vocab.ctx)
        states = [model.state(f"i{phase}.{j}") for j in range(k + 1)]
        for j in range(k):
            cons, _ = model.step(states[j], states[j + 1], (phase + j) % n, f"i{phase}.{j}")
            s.add(*cons)
            s.add(z3.Not(model.property_term(bad, states[j])))
        for j, st in enumerate(states):
            s.add(*model.invariants(st, (phase + j) % n))
        s.add(model.property_term(bad, states[k]))
        s.set("timeout", budget.ms())
        result = s.check()
        if result == z3.sat:
            return False
        if result == z3.unknown:
            return None
    return True


def _counterexample(
    model: SystemModel, prop: Property, m: z3.ModelRef, states: list[State], records: list[Step]
) -> Counterexample:
    vocab = model.vocab
    refs = names_read(prop.condition)
    values = []
    for st in states:
        row = {}
        for ref in refs:
            term = model.state_term(ref, st)
            vt = model.btype[ref.name] if ref.kind == "active" else ref.vtype
            if ref.kind == "steps":
                vt = ref.vtype
            row[label(ref)] = vocab.read(m, term, vt)
        values.append(row)
    ticks, behaviours, sensed = [], [], []
    for rec in records:
        ticks.append(m.evaluate(rec.tick, True).as_long())  # type: ignore[union-attr]
        behaviours.append(
            {sub: vocab.read(m, term, model.btype[sub]) for sub, term in rec.behaviour.items()}
        )
        sensed.append(
            {
                key: vocab.read(m, term, model.system.devices[key[0]].outputs[key[1]].vtype)
                for key, term in rec.sensed.items()
            }
        )
    return Counterexample(model.base, ticks, behaviours, sensed, values)


def table(cex: Counterexample, subsystems: list[str]) -> list[list[str]]:
    """The counterexample as rows: step, t, each subsystem's behaviour (· when it did not
    step), then the property's names after the step; the first row is the initial state."""
    from redcube.expr.smt import value_text

    names = list(cex.values[0]) if cex.values else []
    rows = [["step", "t (s)", *subsystems, *names]]
    rows.append(
        ["start", "", *("" for _ in subsystems), *(value_text(v) for v in cex.values[0].values())]
    )
    for i, tick in enumerate(cex.ticks):
        t = tick * cex.base_ms / 1000
        rows.append(
            [
                str(i + 1),
                f"{t:.3f}",
                *(cex.behaviours[i].get(s, "·") for s in subsystems),
                *(value_text(v) for v in cex.values[i + 1].values()),
            ]
        )
    return rows
