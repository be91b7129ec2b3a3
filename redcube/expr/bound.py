"""Binding predicates to a subsystem's declarations, compiling them to closures, rendering them.

`bind` resolves every name (memory field, `buffer.field`, built-in `steps`/`t`, a block
result for `when` conditions, or an enum literal) and type-checks every comparison, so a
bound predicate can only fail at run time by reading a buffer that was never written.
`compile_predicate` turns it into a closure over a run-time context object with the
attributes `memory`, `inputs`, `fresh`, `steps`, `t` and `locals`.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from redcube.errors import did_you_mean
from redcube.expr.parse import And, Cmp, Const, ExprError, Name, New, Node, Not, Or, fold, walk
from redcube.spec.types import ValueType, kind_of

BUILTINS: dict[str, ValueType] = {
    "steps": ValueType("int"),
    "t": ValueType("float", unit="s"),
}
"""Names every subsystem may read: steps made in the active behaviour (this one included),
and the time of the current step in seconds."""


@dataclass(frozen=True)
class Ref:
    """A resolved name: where a value comes from and its type."""

    kind: str  # "memory" | "input" | "builtin" | "local"
    name: str  # memory field, input buffer, builtin or local name
    field: str | None
    vtype: ValueType

    @property
    def dotted(self) -> str:
        return f"{self.name}.{self.field}" if self.field else self.name


@dataclass
class Scope:
    """What a predicate (or a block input) may name in one subsystem."""

    memory: Mapping[str, ValueType]
    inputs: Mapping[str, Mapping[str, ValueType]]
    locals: Mapping[str, ValueType] = field(default_factory=dict)
    builtins: Mapping[str, ValueType] = field(default_factory=lambda: BUILTINS)

    def enum_values(self) -> set[str]:
        values = {v for t in self.memory.values() for v in t.values}
        for fields in self.inputs.values():
            values |= {v for t in fields.values() for v in t.values}
        values |= {v for t in self.locals.values() for v in t.values}
        return values

    def names(self) -> list[str]:
        out = list(self.memory) + list(self.builtins) + list(self.locals)
        for buf, fields in self.inputs.items():
            out += [f"{buf}.{f}" for f in fields]
        return out

    def resolve(self, name: str, fld: str | None, col: int) -> Ref:
        """The Ref for `name` (or `name.fld`); ExprError with a suggestion otherwise."""
        if fld is not None:
            if name not in self.inputs:
                raise ExprError(
                    f"'{name}' is not an input buffer",
                    col,
                    hint=did_you_mean(name, list(self.inputs)),
                )
            fields = self.inputs[name]
            if fld not in fields:
                raise ExprError(
                    f"input buffer '{name}' has no field '{fld}'",
                    col,
                    hint=did_you_mean(fld, list(fields)),
                )
            return Ref("input", name, fld, fields[fld])
        if name in self.locals:
            return Ref("local", name, None, self.locals[name])
        if name in self.memory:
            return Ref("memory", name, None, self.memory[name])
        if name in self.builtins:
            return Ref("builtin", name, None, self.builtins[name])
        if name in self.inputs:
            raise ExprError(
                f"'{name}' is an input buffer, not a value",
                col,
                hint=f"use new({name}) or {name}.FIELD",
            )
        raise ExprError(f"unknown name '{name}'", col, hint=did_you_mean(name, self.names()))


@dataclass(frozen=True)
class Var(Node):
    ref: Ref


@dataclass(frozen=True)
class Lit(Node):
    value: Any
    vtype: ValueType


BOOL = ValueType("bool")


def bind(node: Node, scope: Scope) -> Node:
    """Resolve names and check types; the result is boolean-typed. ExprError on mistakes."""
    bound, vtype = _bind(node, scope, None)
    if vtype.kind != "bool":
        raise ExprError(f"a condition must be true or false, not {vtype}", node.col)
    return bound


def _bind(node: Node, scope: Scope, expect: ValueType | None) -> tuple[Node, ValueType]:
    if isinstance(node, Const):
        return _const(node, expect)
    if isinstance(node, Name):
        if (
            node.field is None
            and node.name not in scope.names()
            and node.name in scope.enum_values()
        ):
            if expect is None or expect.kind != "enum":
                raise ExprError(f"enum value '{node.name}' must be compared with an enum", node.col)
            if node.name not in expect.values:
                raise ExprError(
                    f"'{node.name}' is not a value of {expect}",
                    node.col,
                    hint=f"its values: {', '.join(expect.values)}",
                )
            return Lit(node.col, node.name, expect), expect
        try:
            ref = scope.resolve(node.name, node.field, node.col)
        except ExprError as exc:
            if (
                node.field is None
                and expect is not None
                and expect.kind == "enum"
                and exc.message.startswith("unknown name")
            ):
                raise ExprError(
                    f"'{node.name}' is not a value of {expect}",
                    node.col,
                    hint=did_you_mean(node.name, list(expect.values))
                    or f"its values: {', '.join(expect.values)}",
                ) from None
            if exc.hint is None and node.field is None:
                exc.hint = did_you_mean(node.name, scope.names() + sorted(scope.enum_values()))
            raise
        return Var(node.col, ref), ref.vtype
    if isinstance(node, New):
        if node.buffer not in scope.inputs:
            raise ExprError(
                f"new() needs an input buffer; '{node.buffer}' is not one",
                node.col,
                hint=did_you_mean(node.buffer, list(scope.inputs)),
            )
        return node, BOOL
    if isinstance(node, Not):
        return Not(node.col, _boolean(node.operand, scope)), BOOL
    if isinstance(node, (And, Or)):
        parts = tuple(_boolean(p, scope) for p in node.operands)
        return type(node)(node.col, parts), BOOL
    if isinstance(node, Cmp):
        return _cmp(node, scope), BOOL
    raise ExprError("unsupported expression", node.col)


def _boolean(node: Node, scope: Scope) -> Node:
    bound, vtype = _bind(node, scope, BOOL)
    if vtype.kind != "bool":
        raise ExprError(f"expected a condition (true/false) here, found {vtype}", node.col)
    return bound


def _const(node: Const, expect: ValueType | None) -> tuple[Node, ValueType]:
    value = node.value
    if isinstance(value, bool):
        return Lit(node.col, value, BOOL), BOOL
    if isinstance(value, int):
        return Lit(node.col, value, ValueType("int")), ValueType("int")
    if isinstance(value, float):
        return Lit(node.col, value, ValueType("float")), ValueType("float")
    if expect is not None and expect.kind == "enum" and value in expect.values:
        return Lit(node.col, value, expect), expect
    if expect is not None and expect.kind == "enum":
        raise ExprError(
            f"{value!r} is not a value of {expect}",
            node.col,
            hint=f"its values: {', '.join(expect.values)}",
        )
    raise ExprError(f"string {value!r} can be compared only with an enum", node.col)


def _cmp(node: Cmp, scope: Scope) -> Node:
    left, ltype = _bind(node.left, scope, _peek_type(node.right, scope))
    right, rtype = _bind(node.right, scope, ltype)
    if ltype.is_numeric and rtype.is_numeric:
        if ltype.unit and rtype.unit and ltype.unit != rtype.unit:
            raise ExprError(f"cannot compare {ltype} with {rtype}: the units differ", node.col)
        return Cmp(node.col, node.op, left, right)
    ops = kind_of(ltype).comparisons
    if ltype.kind != rtype.kind or not ops:
        raise ExprError(f"cannot compare {ltype} with {rtype}", node.col)
    if node.op not in ops:
        raise ExprError(
            f"'{node.op}' needs numbers; {ltype} values compare only with {' and '.join(ops)}",
            node.col,
        )
    if ltype.kind == "enum" and set(ltype.values) != set(rtype.values):
        raise ExprError(f"cannot compare {ltype} with {rtype}", node.col)
    return Cmp(node.col, node.op, left, right)


def _peek_type(node: Node, scope: Scope) -> ValueType | None:
    if isinstance(node, Name):
        try:
            return scope.resolve(node.name, node.field, node.col).vtype
        except ExprError:
            return None
    return None


_OPS: dict[str, Callable[[Any, Any], bool]] = {
    "==": operator.eq,
    "!=": operator.ne,
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
}


def getter(ref: Ref) -> Callable[[Any], Any]:
    """A function reading `ref` from a run-time context (see the module docstring)."""
    name, fld = ref.name, ref.field
    if ref.kind == "memory":
        return lambda ctx: ctx.memory[name]
    if ref.kind == "input":
        return lambda ctx: ctx.inputs[name][fld]
    if ref.kind == "local":
        return lambda ctx: ctx.locals[name]
    if name == "steps":
        return lambda ctx: ctx.steps
    return lambda ctx: ctx.t


def compile_predicate(node: Node) -> Callable[[Any], bool]:
    """Compile a bound predicate into a closure `ctx -> bool`."""
    return fold(node, _compiled)


def _compiled(node: Node, parts: list[Callable[[Any], Any]]) -> Callable[[Any], Any]:
    if isinstance(node, Lit):
        value = node.value
        return lambda ctx: value
    if isinstance(node, Var):
        return getter(node.ref)
    if isinstance(node, New):
        buf = node.buffer
        return lambda ctx: ctx.fresh[buf]
    if isinstance(node, Not):
        inner = parts[0]
        return lambda ctx: not inner(ctx)
    if isinstance(node, And):
        if len(parts) == 2:
            a, b = parts
            return lambda ctx: bool(a(ctx)) and bool(b(ctx))
        return lambda ctx: all(p(ctx) for p in parts)
    if isinstance(node, Or):
        return lambda ctx: any(p(ctx) for p in parts)
    if isinstance(node, Cmp):
        op = _OPS[node.op]
        left, right = parts
        return lambda ctx: bool(op(left(ctx), right(ctx)))
    raise TypeError(f"not a bound predicate node: {node!r}")


def refs_of(node: Node) -> list[Ref]:
    """Every Ref a bound predicate reads, in order of appearance."""
    return [n.ref for n in walk(node) if isinstance(n, Var)]


def buffers_tested(node: Node) -> list[str]:
    """Input buffers whose freshness a predicate tests with new()."""
    return [n.buffer for n in walk(node) if isinstance(n, New)]
