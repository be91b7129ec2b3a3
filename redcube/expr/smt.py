"""Predicates as formulas of an SMT solver (z3): the one translation every proof uses.

A bound predicate becomes a z3 formula over one constant per name it reads: `new(x)` is a
boolean, a `bool` field a boolean, an `enum` field a constant of a finite sort with exactly
the enum's values (two enums with the same values share the sort), an `int` an integer and
a `float` a real number. Literals are read exactly as written (`0.3` is 3/10), and an int
compared with a float is converted, so a comparison means what it means in Python for
every value a run can produce. Units are the checker's concern and do not appear here.

`Vocabulary` owns the z3 context and the constants; `encode` translates, with a hook that
lets a caller put any term in place of a name (a memory field that is never written is its
initial value; in `redcube check`, a field of step k is that step's constant).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from redcube.expr.bound import Lit, Var
from redcube.expr.parse import And, Cmp, New, Node, Not, Or, fold
from redcube.spec.types import REGISTRY, ValueType, kind_of


@dataclass(frozen=True)
class Arith(Node):
    """`left + right` or `left - right`: only in a block's contract (`ensures`)."""

    op: str
    left: Node
    right: Node

    @property
    def parts(self) -> tuple[Node, ...]:
        return (self.left, self.right)


Key = tuple[str, str]  # ("new", buffer) | ("var", dotted name)
Resolver = Callable[[Var], "z3.ExprRef | None"]
NewResolver = Callable[[str], "z3.BoolRef | None"]

SUPPORTED = tuple(name for name, kind in REGISTRY.items() if kind.smt is not None)
"""The kinds a predicate can read: those the registry gives a solver sort (`Kind.smt`)."""


def _sort(vtype: ValueType) -> str | None:
    """The solver sort of a type: 'bool', 'int', 'real', 'enum', or None."""
    return kind_of(vtype).smt


def exact(value: float | int) -> Fraction:
    """A number as the decimal it is written as: 0.3 is 3/10, not the nearest double."""
    if isinstance(value, int):
        return Fraction(value)
    return Fraction(repr(float(value)))


class Vocabulary:
    """The z3 constants of a set of predicates (one per name), in their own z3 context."""

    def __init__(self, ctx: z3.Context | None = None) -> None:
        self.ctx = ctx if ctx is not None else z3.Context()
        self.consts: dict[Key, tuple[z3.ExprRef, ValueType]] = {}
        self._sorts: dict[tuple[str, ...], tuple[z3.SortRef, dict[str, z3.ExprRef]]] = {}
        self._fresh = 0

    # -- sorts and values ----------------------------------------------------------------
    def enum_sort(self, values: tuple[str, ...]) -> tuple[z3.SortRef, dict[str, z3.ExprRef]]:
        """The finite sort of an enum with `values` (shared by enums of the same values)."""
        key = tuple(sorted(values))
        if key not in self._sorts:
            name = f"enum{len(self._sorts)}"
            sort, consts = z3.EnumSort(name, [f"{name}.{v}" for v in key], ctx=self.ctx)
            self._sorts[key] = (sort, dict(zip(key, consts, strict=True)))
        return self._sorts[key]

    def sort(self, vtype: ValueType) -> z3.SortRef:
        if _sort(vtype) == "bool":
            return z3.BoolSort(self.ctx)
        if _sort(vtype) == "int":
            return z3.IntSort(self.ctx)
        if _sort(vtype) == "real":
            return z3.RealSort(self.ctx)
        if _sort(vtype) == "enum" and vtype.values:
            return self.enum_sort(vtype.values)[0]
        raise TypeError(f"no solver sort for {vtype}")

    def value(self, vtype: ValueType, value: Any) -> z3.ExprRef:
        """A literal of `vtype` as a z3 term."""
        if _sort(vtype) == "bool":
            return z3.BoolVal(bool(value), self.ctx)
        if _sort(vtype) == "int":
            return z3.IntVal(int(value), self.ctx)
        if _sort(vtype) == "real":
            return z3.RealVal(exact(value), self.ctx)
        if _sort(vtype) == "enum":
            return self.enum_sort(vtype.values)[1][value]
        raise TypeError(f"no solver value for {vtype}")

    # -- constants -----------------------------------------------------------------------
    def const(self, name: str, vtype: ValueType) -> z3.ExprRef:
        """A new z3 constant of `vtype`, not registered under a key."""
        return z3.Const(name, self.sort(vtype))

    def term(self, key: Key, vtype: ValueType) -> z3.ExprRef:
        """The constant of `key` (made on first use)."""
        if key not in self.consts:
            label = f"new({key[1]})" if key[0] == "new" else key[1]
            self.consts[key] = (self.const(label, vtype), vtype)
        return self.consts[key][0]

    def fresh(self, label: str, vtype: ValueType) -> z3.ExprRef:
        """A constant that no key names (e.g. a copy to quantify over)."""
        self._fresh += 1
        return self.const(f"{label}!{self._fresh}", vtype)

    def read(self, model: z3.ModelRef, term: z3.ExprRef, vtype: ValueType) -> Any:
        """The Python value of `term` in `model`: bool, int, Fraction or an enum value."""
        v = model.evaluate(term, model_completion=True)
        if _sort(vtype) == "bool":
            return z3.is_true(v)
        if _sort(vtype) == "int":
            return v.as_long()
        if _sort(vtype) == "real":
            if z3.is_algebraic_value(v):  # irrational: cannot come from these formulas
                v = v.approx(20)
            return Fraction(v.as_fraction())
        _, consts = self.enum_sort(vtype.values)
        for name, c in consts.items():
            if z3.eq(c, v):
                return name
        raise ValueError(f"not a value of {vtype}: {v}")


BOOL = ValueType("bool")


def encode(
    node: Node,
    vocab: Vocabulary,
    resolve: Resolver | None = None,
    resolve_new: NewResolver | None = None,
) -> z3.BoolRef:
    """The z3 formula of a bound predicate. `resolve` may give any name its own term
    (return None for the name's own constant); `resolve_new` likewise for new(buffer)."""

    def visit(n: Node, parts: list[z3.ExprRef]) -> z3.ExprRef:
        if isinstance(n, Lit):
            return vocab.value(n.vtype, n.value)
        if isinstance(n, Var):
            term = resolve(n) if resolve is not None else None
            if term is None:
                term = vocab.term(("var", n.ref.dotted), n.ref.vtype)
            return term
        if isinstance(n, New):
            term = resolve_new(n.buffer) if resolve_new is not None else None
            return term if term is not None else vocab.term(("new", n.buffer), BOOL)
        if isinstance(n, Not):
            return z3.Not(parts[0])
        if isinstance(n, And):
            return z3.And(*parts)
        if isinstance(n, Or):
            return z3.Or(*parts)
        if isinstance(n, Cmp):
            return _compare(n.op, *parts)
        if isinstance(n, Arith):
            a, b = _numbers(*parts)
            return a + b if n.op == "+" else a - b
        raise TypeError(f"not a bound predicate node: {n!r}")

    result: z3.BoolRef = fold(node, visit)
    return result


def _numbers(a: z3.ExprRef, b: z3.ExprRef) -> tuple[z3.ExprRef, z3.ExprRef]:
    if z3.is_arith(a) and z3.is_arith(b):
        if z3.is_int(a) and z3.is_real(b):
            a = z3.ToReal(a)
        elif z3.is_real(a) and z3.is_int(b):
            b = z3.ToReal(b)
    return a, b


def _compare(op: str, a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef:
    a, b = _numbers(a, b)
    if op == "==":
        return a == b
    if op == "!=":
        return a != b
    if op == "<":
        return a < b
    if op == "<=":
        return a <= b
    if op == ">":
        return a > b
    return a >= b


def value_text(value: Any) -> str:
    """A value as predicates write it: true/false, 3 rather than 3.0, 0.5, FREE."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Fraction):
        if value.denominator == 1:
            return str(value.numerator)
        as_float = float(value)
        if exact(as_float) == value:
            return repr(as_float)
        return f"{as_float:.12g}"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    if isinstance(value, float):
        return f"{value:.12g}"
    return str(value)
