"""Facts about predicates decided by the SMT solver: satisfiable, exclusive, exhaustive.

A `Prover` holds one subsystem's vocabulary, the memory fields that are constants (their
initial values, since nothing writes them) and a time budget shared by all its queries.
Every query has a time limit; a query the solver cannot decide in time is `Unknown`, never
an exception and never a hang. A failure comes with a `Situation`: the model the solver
found, made readable — each name in turn is given the simplest value that keeps the
situation real (false before true, an enum's values in declared order, for numbers one
value per region their literals cut the line into, smallest first), so the counterexample
is the first one in the same order the documentation uses, and is always a true one.
"""

from __future__ import annotations

import re
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import z3

from redcube.expr.bound import Lit, Var
from redcube.expr.limits import DEFAULT_TIMEOUT_S as DEFAULT_TIMEOUT_S
from redcube.expr.parse import Cmp, New, Node, walk
from redcube.expr.smt import BOOL, Key, Vocabulary, encode, exact, value_text
from redcube.spec.types import ValueType

GRACE_MS = 100
"""How long a query may still take once a subsystem's time limit has run out."""

_time_limit: ContextVar[float] = ContextVar("proof_time_limit", default=DEFAULT_TIMEOUT_S)


def time_limit_s() -> float:
    """The time limit of one subsystem's proofs in force here (see `time_limit`)."""
    return _time_limit.get()


@contextmanager
def time_limit(seconds: float | None) -> Iterator[None]:
    """Give every subsystem's proofs `seconds` (None: the default) while the block runs:
    `with time_limit(10): check_spec(path)`."""
    token = _time_limit.set(DEFAULT_TIMEOUT_S if seconds is None else float(seconds))
    try:
        yield
    finally:
        _time_limit.reset(token)


class Budget:
    """A deadline shared by several solver queries."""

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds
        self.deadline = time.monotonic() + seconds

    def ms(self) -> int:
        """What is left, in ms; once it has run out, a short grace for each later query, so
        that the questions a solver answers at once still get their answer."""
        return max(GRACE_MS, int((self.deadline - time.monotonic()) * 1000))

    @property
    def expired(self) -> bool:
        return time.monotonic() >= self.deadline


@dataclass(frozen=True)
class Unknown:
    """A query the solver did not decide; `reason` says why, in words."""

    reason: str


@dataclass(frozen=True)
class Situation:
    """Values of the names a failure depends on, in the order they are listed."""

    values: tuple[tuple[str, Any], ...]

    def text(self) -> str:
        return ", ".join(f"{name} = {value_text(v)}" for name, v in self.values)


@dataclass(frozen=True)
class Atom:
    """A name a predicate reads, as the solver sees it."""

    key: Key
    vtype: ValueType

    @property
    def label(self) -> str:
        return f"new({self.key[1]})" if self.key[0] == "new" else self.key[1]


def atoms_of(nodes: Iterable[Node], constants: Mapping[str, Any] = {}) -> list[Atom]:  # noqa: B006
    """The names the predicates read that are not constants: new() first, then by name."""
    found: dict[Key, Atom] = {}
    for root in nodes:
        for n in walk(root):
            if isinstance(n, New):
                found.setdefault(("new", n.buffer), Atom(("new", n.buffer), BOOL))
            elif isinstance(n, Var) and n.ref.dotted not in constants:
                found.setdefault(("var", n.ref.dotted), Atom(("var", n.ref.dotted), n.ref.vtype))
    return sorted(found.values(), key=lambda a: (a.key[0] != "new", _natural(a.key[1])))


def _natural(name: str) -> list[Any]:
    """Sorting key that puts b2 before b10."""
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name)]


def constants_read(nodes: Iterable[Node], constants: Mapping[str, Any]) -> list[str]:
    """The constant names the predicates read, sorted."""
    names = {n.ref.dotted for root in nodes for n in walk(root) if isinstance(n, Var)}
    return sorted(names & set(constants))


@dataclass
class Prover:
    """One subsystem's queries: a vocabulary, its constants, a time budget."""

    budget: Budget
    constants: Mapping[str, tuple[Any, ValueType]] = field(default_factory=dict)
    period_ms: int | None = None
    vocab: Vocabulary = field(default_factory=Vocabulary)

    def formula(self, node: Node) -> z3.BoolRef:
        """`node` with every constant replaced by its value."""

        def resolve(v: Var) -> z3.ExprRef | None:
            if v.ref.kind == "memory" and v.ref.name in self.constants:
                value, vtype = self.constants[v.ref.name]
                return self.vocab.value(vtype, value)
            return None

        return encode(node, self.vocab, resolve)

    def domain(self) -> list[z3.BoolRef]:
        """What the built-in names can be: steps ≥ 0; t a whole number of periods ≥ 0."""
        out = []
        ctx = self.vocab.ctx
        if ("var", "steps") in self.vocab.consts:
            out.append(self.vocab.consts[("var", "steps")][0] >= 0)
        if ("var", "t") in self.vocab.consts:
            t = self.vocab.consts[("var", "t")][0]
            if self.period_ms is None:
                out.append(t >= 0)
            else:
                n = z3.Int("t_periods", ctx)
                out += [n >= 0, t == z3.ToReal(n) * z3.RealVal(Fraction(self.period_ms, 1000), ctx)]
        return out

    def solver(self) -> z3.Solver:
        s = z3.Solver(ctx=self.vocab.ctx)
        s.set("timeout", self.budget.ms())
        return s

    def check(self, *formulas: z3.BoolRef) -> z3.ModelRef | None | Unknown:
        """A model where all `formulas` hold, None when none exists, or Unknown."""
        s = self.solver()
        s.add(*formulas, *self.domain())
        result = s.check()
        if result == z3.sat:
            return s.model()
        if result == z3.unsat:
            return None
        reason = s.reason_unknown()
        return Unknown(self._limit() if "timeout" in reason or "canceled" in reason else reason)

    def _limit(self) -> str:
        return f"the time limit ({self.budget.seconds:g} s) ran out"

    # -- readable counterexamples ----------------------------------------------------------
    def situation(
        self,
        formulas: Sequence[z3.BoolRef],
        nodes: Sequence[Node],
        model: z3.ModelRef,
        atoms: Sequence[Atom] | None = None,
    ) -> tuple[Situation, z3.ModelRef]:
        """The simplest situation in which `formulas` hold, over `atoms` (by default, every
        name of `nodes` that is not a constant); the numbers `nodes` compare each name with
        give the values tried first."""
        atoms = atoms_of(nodes, self.constants) if atoms is None else list(atoms)
        s = self.solver()
        s.add(*formulas, *self.domain())
        for atom in atoms:
            term = self.vocab.term(atom.key, atom.vtype)
            for candidate in self._candidates(atom, nodes):
                if self.budget.expired:
                    break
                s.push()
                s.add(term == self.vocab.value(atom.vtype, candidate))
                s.set("timeout", self.budget.ms())
                if s.check() == z3.sat:
                    break
                s.pop()
        if not self.budget.expired:
            s.set("timeout", self.budget.ms())
            if s.check() == z3.sat:
                model = s.model()
        values = tuple(
            (a.label, self.vocab.read(model, self.vocab.term(a.key, a.vtype), a.vtype))
            for a in atoms
        )
        return Situation(values), model

    def _candidates(self, atom: Atom, nodes: Sequence[Node]) -> list[Any]:
        vtype = atom.vtype
        if vtype.kind == "bool":
            return [False, True]
        if vtype.kind == "enum":
            return list(vtype.values)
        cuts = sorted(self._cuts(atom.key[1], nodes))
        points = list(representatives(cuts, vtype.kind == "int")) if cuts else []
        points += [0, 1, -1]
        seen, out = set(), []
        for p in points:
            value = int(p) if vtype.kind == "int" else exact(p)
            if value not in seen:
                seen.add(value)
                out.append(value)
        return out

    def _cuts(self, name: str, nodes: Sequence[Node]) -> set[float]:
        """The numbers `name` is compared with: literals, and constants' values."""
        cuts: set[float] = set()
        for root in nodes:
            for n in walk(root):
                if not isinstance(n, Cmp):
                    continue
                for side, other in ((n.left, n.right), (n.right, n.left)):
                    if not (isinstance(side, Var) and side.ref.dotted == name):
                        continue
                    if isinstance(other, Lit) and not isinstance(other.value, (bool, str)):
                        cuts.add(float(other.value))
                    elif isinstance(other, Var) and other.ref.dotted in self.constants:
                        value = self.constants[other.ref.dotted][0]
                        if isinstance(value, (int, float)) and not isinstance(value, bool):
                            cuts.add(float(value))
        return cuts


def representatives(cuts: list[float], integer: bool) -> tuple[float, ...]:
    """One value for every region the cuts divide the line into, the cuts included: for
    0.5 and 2, −0.5, 0.5, 1, 1.25, 1.5, 2 and 3; for integers, whole numbers only."""
    points: set[float] = set()
    for i, c in enumerate(cuts):
        points.add(c)
        points.add(c - 1)
        points.add(c + 1)
        if i + 1 < len(cuts) and not integer:
            points.add((c + cuts[i + 1]) / 2)
    if integer:
        points = {p for p in points if float(p).is_integer()}
        for c in cuts:
            if not float(c).is_integer():
                points |= {float(int(c // 1)), float(int(c // 1) + 1)}
    return tuple(sorted(points))


# -- the selection proofs ------------------------------------------------------------------
@dataclass
class Selection:
    """Whether exactly one of some conditions holds in every situation.

    `overlap`: a situation where several hold (with their indices), None when exclusive;
    `gap`: one where none holds, None when exhaustive; either may be Unknown instead.
    """

    atoms: list[Atom]
    overlap: tuple[Situation, list[int]] | Unknown | None = None
    gap: Situation | Unknown | None = None

    @property
    def proven(self) -> bool:
        return self.overlap is None and self.gap is None


def check_selection(prover: Prover, conditions: Sequence[Node]) -> Selection:
    """Mutual exclusion and exhaustiveness of `conditions`, by two solver queries."""
    formulas = [prover.formula(c) for c in conditions]
    verdict = Selection(atoms_of(conditions, prover.constants))
    if len(formulas) > 1:
        several = z3.AtLeast(*formulas, 2)
        found = prover.check(several)
        if isinstance(found, Unknown):
            verdict.overlap = found
        elif found is not None:
            situation, model = prover.situation([several], conditions, found)
            holding = [i for i, f in enumerate(formulas) if z3.is_true(model.evaluate(f, True))]
            verdict.overlap = (situation, holding)
    none = z3.Not(z3.Or(*formulas))
    found = prover.check(none)
    if isinstance(found, Unknown):
        verdict.gap = found
    elif found is not None:
        verdict.gap = prover.situation([none], conditions, found)[0]
    return verdict


def satisfiable(prover: Prover, node: Node) -> bool | Unknown:
    """Whether some situation makes `node` true."""
    found = prover.check(prover.formula(node))
    return found if isinstance(found, Unknown) else found is not None
