"""The language of properties: conditions over the whole system, as `redcube check` reads them.

A property is a predicate (the syntax of docs/predicates.md) whose names reach anywhere in
the system, plus one more comparison, `SUBSYSTEM in BEHAVIOUR`:

    c1.STATUS == BUSY          memory field STATUS of subsystem c1
    STATUS == BUSY             the same, when only one subsystem has a field STATUS
    lamps.x_c.green            field green of lamps' input buffer x_c
    new(lamps.x_c)             whether x_c holds data lamps has not consumed
    L1.green                   what the real effector L1 was last commanded (its default
                               until the first command)
    c1 in Pick                 c1's active behaviour is Pick (`in (Pick, Place)`, `not in`)
    c1.steps, t                c1's steps in its active behaviour; the time, in s

In a system of several agents a subsystem is named by its agent, AGENT.SUBSYSTEM (its key,
as runs name it): `a1.c.token`, `a2.c.x_t.token`, `new(a2.c.x_t)`, `a1.c in Hold`.

It is parsed with Python's parser and accepted only from an allowlist, like every
condition, and bound into the same nodes (`redcube.expr`), with these `Ref` kinds:
memory (name `sub.field`), input (name `sub.buffer`, field), device (name, channel),
active (name `sub`), steps (name `sub`) and builtin `t`; `new()` names `sub.buffer`; `sub`
is the subsystem's key (`a2.c`), so the last dot of a name ends it.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass

from redcube.errors import did_you_mean
from redcube.expr.bound import Lit, Ref, Var
from redcube.expr.parse import MAX_LENGTH, And, Cmp, ExprError, New, Node, Not, Or, walk
from redcube.expr.smt import SUPPORTED
from redcube.spec import ir
from redcube.spec.types import ValueType

NONE = "(none)"
"""The value of a subsystem's active behaviour between two behaviours."""

BOOL = ValueType("bool")
_CMP = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}
_CONSTANTS = {"true": True, "false": False, "True": True, "False": False}
TRACKED = SUPPORTED
"""The kinds a property reads: those the solver has a sort for (the registry's `Kind.smt`)."""


@dataclass(frozen=True)
class Property:
    """A checked property: `never` a bad condition (an `always` is kept as its negation)."""

    name: str
    kind: str  # "never" | "always"
    text: str
    condition: Node  # what `kind` says of it
    meaning: str | None = None

    @property
    def bad(self) -> Node:
        """The condition a violating state satisfies."""
        return self.condition if self.kind == "never" else Not(0, self.condition)

    @property
    def statement(self) -> str:
        return f"{self.kind} {self.text}"


def behaviours_type(sub: ir.Subsystem) -> ValueType:
    return ValueType("enum", values=(*sub.behaviours, NONE))


class _Binder:
    def __init__(
        self,
        system: ir.System | None,
        ports: dict[str, ValueType] | None = None,
        params: dict[str, object] | None = None,
    ) -> None:
        self.system = system
        self.subs = {s.key: s for s in system.subsystems()} if system else {}
        self.ports = ports
        self.params = params or {}

    def error(self, message: str, node: ast.AST, hint: str | None = None) -> ExprError:
        return ExprError(message, getattr(node, "col_offset", 0), hint)

    # -- names ---------------------------------------------------------------------------
    def all_names(self) -> list[str]:
        out = []
        for s in self.subs.values():
            out += [f"{s.key}.{f}" for f in s.memory] + list(s.memory) + [f"{s.key}.steps"]
            for b, buf in s.inputs.items():
                out += [f"{s.key}.{b}.{f}" for f in buf.fields]
        for d in self.system.devices.values():
            out += [f"{d.name}.{c}" for c in d.inputs]
        return out

    def memory(self, sub: ir.Subsystem, field: str, node: ast.AST) -> Var:
        f = sub.memory[field]
        self.tracked(f.vtype, f"{sub.key}.{field}", node)
        return Var(node.col_offset, Ref("memory", f"{sub.key}.{field}", None, f.vtype))

    def tracked(self, vtype: ValueType, what: str, node: ast.AST) -> None:
        if vtype.kind not in TRACKED:
            raise self.error(
                f"'{what}' is a {vtype.kind}: a property can read "
                f"{', '.join(TRACKED[:-1])} and {TRACKED[-1]} values only",
                node,
            )

    def dotted(self, node: ast.AST) -> list[str] | None:
        parts = []
        while isinstance(node, ast.Attribute):
            parts.append(node.attr)
            node = node.value
        if not isinstance(node, ast.Name):
            return None
        return [node.id, *reversed(parts)]

    def split_sub(self, parts: list[str]) -> tuple[str | None, list[str]]:
        """The subsystem key a dotted name starts with (`c1`, or `a2.c` in a system of
        several agents) and the parts after it; (None, parts) when it starts with none."""
        if len(parts) > 2 and ".".join(parts[:2]) in self.subs:
            return ".".join(parts[:2]), parts[2:]
        if len(parts) > 1 and parts[0] in self.subs:
            return parts[0], parts[1:]
        return None, parts

    def name(self, node: ast.AST, expect: ValueType | None) -> Node:
        if self.ports is not None:
            return self.port(node, expect)
        parts = self.dotted(node)
        head, rest = self.split_sub(parts) if parts is not None else (None, [])
        if parts is None or len(rest) > (2 if head is not None else 3):
            raise self.error(
                "names are FIELD, SUBSYSTEM.FIELD, SUBSYSTEM.BUFFER.FIELD or DEVICE.CHANNEL"
                + (" (SUBSYSTEM is AGENT.SUBSYSTEM)" if self.multi else ""),
                node,
            )
        if any(p.startswith("_") for p in parts):
            raise self.error(f"name '{'.'.join(parts)}' is not allowed", node)
        text = ".".join(parts)
        if len(parts) == 1:
            return self.bare(parts[0], node, expect)
        if head is not None:
            sub = self.subs[head]
            parts = [head, *rest]
            if len(parts) == 2:
                if parts[1] in sub.memory:
                    return self.memory(sub, parts[1], node)
                if parts[1] == "steps":
                    return Var(node.col_offset, Ref("steps", head, None, ValueType("int")))
                raise self.error(
                    f"subsystem {head} has no memory field '{parts[1]}'",
                    node,
                    did_you_mean(parts[1], list(sub.memory)),
                )
            buf = sub.inputs.get(parts[1])
            if buf is None:
                raise self.error(
                    f"subsystem {head} has no input buffer '{parts[1]}'",
                    node,
                    did_you_mean(parts[1], list(sub.inputs)),
                )
            if parts[2] not in buf.fields:
                raise self.error(
                    f"input buffer {head}.{parts[1]} has no field '{parts[2]}'",
                    node,
                    did_you_mean(parts[2], list(buf.fields)),
                )
            vtype = buf.fields[parts[2]].vtype
            self.tracked(vtype, text, node)
            return Var(node.col_offset, Ref("input", f"{head}.{parts[1]}", parts[2], vtype))
        owners = [k for k, s in self.subs.items() if k != s.name and s.name == parts[0]]
        if self.multi and owners:  # SUBSYSTEM.… without its agent
            after = ".".join(parts[1:])
            raise self.error(
                f"'{text}': subsystem '{parts[0]}' must be named with its agent in a system "
                "of several agents",
                node,
                hint="write " + " or ".join(f"{k}.{after}" for k in owners),
            )
        if text in self.subs:  # AGENT.SUBSYSTEM alone
            raise self.error(
                f"'{text}' is a subsystem: compare its behaviour with 'in', e.g. {text} in "
                f"{next(iter(self.subs[text].behaviours))}",
                node,
            )
        head = parts[0]
        device = self.system.devices.get(head)
        if device is not None and len(parts) == 2:
            if parts[1] not in device.inputs:
                what = "channel" if device.inputs else "input channel (it is a receptor)"
                raise self.error(
                    f"device {head} has no {what} '{parts[1]}': a property reads what a real "
                    "effector was last commanded",
                    node,
                    did_you_mean(parts[1], list(device.inputs)),
                )
            vtype = device.inputs[parts[1]].vtype
            self.tracked(vtype, text, node)
            return Var(node.col_offset, Ref("device", head, parts[1], vtype))
        raise self.error(
            f"unknown name '{text}'",
            node,
            did_you_mean(text, self.all_names()) or self.agent_hint(),
        )

    @property
    def multi(self) -> bool:
        return self.system is not None and len(self.system.agents) > 1

    def agent_hint(self) -> str | None:
        """In a system of several agents, how its subsystems are named."""
        if not self.multi:
            return None
        return "a subsystem of a system of several agents is AGENT.SUBSYSTEM: " + ", ".join(
            self.subs
        )

    def port(self, node: ast.AST, expect: ValueType | None) -> Node:
        """A name in a block's contract: a port, a parameter (its value) or an enum value."""
        assert self.ports is not None
        if not isinstance(node, ast.Name):
            raise self.error("a contract names the block's ports and parameters only", node)
        name = node.id
        if name in _CONSTANTS:
            return Lit(node.col_offset, _CONSTANTS[name], BOOL)
        if name in self.ports:
            vtype = self.ports[name]
            self.tracked(vtype, name, node)
            return Var(node.col_offset, Ref("local", name, None, vtype))
        if name in self.params:
            value = self.params[name]
            if isinstance(value, bool):
                return Lit(node.col_offset, value, BOOL)
            if _number(value):
                return self.number(value, node)  # type: ignore[arg-type]
            raise self.error(f"parameter '{name}' is not a number or a boolean", node)
        if expect is not None and expect.kind == "enum" and name in expect.values:
            return Lit(node.col_offset, name, expect)
        raise self.error(
            f"unknown name '{name}'", node, did_you_mean(name, [*self.ports, *self.params])
        )

    def arith(self, node: ast.BinOp) -> Node:
        from redcube.expr.smt import Arith

        if self.ports is None or not isinstance(node.op, (ast.Add, ast.Sub)):
            raise self.error(
                "arithmetic is allowed only in a block's contract, and only + and -", node
            )
        a, b = self.convert(node.left), self.convert(node.right)
        if not (_vtype(a).is_numeric and _vtype(b).is_numeric):
            raise self.error("+ and - need numbers", node)
        kind = "int" if _type(a) == _type(b) == "int" else "float"
        out = Arith(node.col_offset, "+" if isinstance(node.op, ast.Add) else "-", a, b)
        object.__setattr__(out, "vtype", ValueType(kind))
        return out

    def bare(self, name: str, node: ast.AST, expect: ValueType | None) -> Node:
        if name in _CONSTANTS:
            return Lit(node.col_offset, _CONSTANTS[name], BOOL)
        if name == "t":
            return Var(node.col_offset, Ref("builtin", "t", None, ValueType("float", unit="s")))
        owners = [s for s in self.subs.values() if name in s.memory]
        if len(owners) == 1:
            return self.memory(owners[0], name, node)
        if len(owners) > 1:
            raise self.error(
                f"'{name}' is a memory field of {', '.join(s.key for s in owners)}: say which",
                node,
                hint=f"e.g. {owners[0].key}.{name}",
            )
        if expect is not None and expect.kind == "enum":
            if name in expect.values:
                return Lit(node.col_offset, name, expect)
            raise self.error(
                f"'{name}' is not a value of {expect}",
                node,
                hint=did_you_mean(name, list(expect.values))
                or f"its values: {', '.join(expect.values)}",
            )
        if name in self.subs:
            raise self.error(
                f"'{name}' is a subsystem: compare its behaviour with 'in', e.g. {name} in "
                f"{next(iter(self.subs[name].behaviours))}",
                node,
            )
        raise self.error(
            f"unknown name '{name}'",
            node,
            did_you_mean(name, self.all_names()) or self.agent_hint(),
        )

    # -- the tree ------------------------------------------------------------------------
    def convert(self, node: ast.AST, expect: ValueType | None = None) -> Node:
        col = getattr(node, "col_offset", 0)
        if isinstance(node, ast.BoolOp):
            parts = tuple(self.boolean(v) for v in node.values)
            return And(col, parts) if isinstance(node.op, ast.And) else Or(col, parts)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            return Not(col, self.boolean(node.operand))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            if isinstance(node.operand, ast.Constant) and _number(node.operand.value):
                return self.number(-node.operand.value, node)
            raise self.error("only a minus sign before a number is allowed here", node)
        if isinstance(node, ast.Compare):
            return self.compare(node)
        if isinstance(node, (ast.Name, ast.Attribute)):
            return self.name(node, expect)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool):
                return Lit(col, node.value, BOOL)
            if _number(node.value):
                return self.number(node.value, node)
            if isinstance(node.value, str) and expect is not None and expect.kind == "enum":
                if node.value in expect.values:
                    return Lit(col, node.value, expect)
                raise self.error(f"'{node.value}' is not a value of {expect}", node)
            raise self.error(f"constant {node.value!r} is not allowed here", node)
        if isinstance(node, ast.Call):
            return self.new(node)
        if isinstance(node, ast.BinOp):
            return self.arith(node)
        raise self.error(
            f"{type(node).__name__} is not allowed in a property",
            node,
            hint="allowed: not, and, or, comparisons, names, new(SUBSYSTEM.BUFFER), "
            "SUBSYSTEM in BEHAVIOUR",
        )

    def number(self, value: float, node: ast.AST) -> Lit:
        if isinstance(value, float) and not (abs(value) < 1e300):
            raise self.error("numbers in a property must be finite", node)
        if isinstance(value, int) and abs(value) >= 2**63:
            raise self.error("whole numbers in a property must fit in 64 bits", node)
        kind = "int" if isinstance(value, int) else "float"
        return Lit(node.col_offset, value, ValueType(kind))

    def boolean(self, node: ast.AST) -> Node:
        out = self.convert(node, BOOL)
        if _type(out) != "bool":
            raise self.error("expected a condition (true/false) here", node)
        return out

    def new(self, node: ast.Call) -> Node:
        ok = isinstance(node.func, ast.Name) and node.func.id == "new"
        if not ok or node.keywords or len(node.args) != 1:
            raise self.error("the only function in a property is new(SUBSYSTEM.BUFFER)", node)
        parts = self.dotted(node.args[0])
        if parts is not None and len(parts) == 3 and ".".join(parts[:2]) in self.subs:
            parts = [".".join(parts[:2]), parts[2]]
        if parts is None or len(parts) > 2:
            raise self.error("new() takes an input buffer: new(SUBSYSTEM.BUFFER)", node)
        if len(parts) == 1:
            owners = [s for s in self.subs.values() if parts[0] in s.inputs]
            if len(owners) != 1:
                raise self.error(
                    f"new({parts[0]}): name the subsystem, new(SUBSYSTEM.{parts[0]})"
                    if owners
                    else f"no subsystem has an input buffer '{parts[0]}'",
                    node,
                )
            parts = [owners[0].key, parts[0]]
        sub = self.subs.get(parts[0])
        if sub is None or parts[1] not in sub.inputs:
            raise self.error(f"'{'.'.join(parts)}' is not an input buffer", node)
        return New(node.col_offset, f"{parts[0]}.{parts[1]}")

    def compare(self, node: ast.Compare) -> Node:
        operands = [node.left, *node.comparators]
        pairs: list[Node] = []
        for op, left, right in zip(node.ops, operands, operands[1:], strict=False):
            if isinstance(op, (ast.In, ast.NotIn)):
                pairs.append(self.membership(left, right, isinstance(op, ast.NotIn), node))
                continue
            if type(op) not in _CMP:
                raise self.error(f"operator {type(op).__name__} is not allowed", node)
            a = self.convert(left, self.peek(right))
            b = self.convert(right, _vtype(a))
            ta, tb = _vtype(a), _vtype(b)
            sym = _CMP[type(op)]
            if ta.is_numeric and tb.is_numeric:
                if ta.unit and tb.unit and ta.unit != tb.unit:
                    raise self.error(f"cannot compare {ta} with {tb}: the units differ", node)
            elif ta.kind != tb.kind or (ta.kind == "enum" and set(ta.values) != set(tb.values)):
                raise self.error(f"cannot compare {ta} with {tb}", node)
            elif sym not in ("==", "!="):
                raise self.error(f"'{sym}' needs numbers", node)
            pairs.append(Cmp(node.col_offset, sym, a, b))
        return pairs[0] if len(pairs) == 1 else And(node.col_offset, tuple(pairs))

    def peek(self, node: ast.AST) -> ValueType | None:
        if isinstance(node, (ast.Name, ast.Attribute)):
            try:
                return _vtype(self.name(node, None))
            except ExprError:
                return None
        return None

    def membership(self, left: ast.AST, right: ast.AST, negated: bool, node: ast.AST) -> Node:
        parts = self.dotted(left) if isinstance(left, (ast.Name, ast.Attribute)) else None
        key = ".".join(parts) if parts else None
        owners = [k for k, s in self.subs.items() if k != s.name and s.name == key]
        if owners:
            raise self.error(
                f"subsystem '{key}' must be named with its agent in a system of several agents",
                node,
                hint="write " + " or ".join(f"{k} in …" for k in owners),
            )
        if key not in self.subs:
            raise self.error(
                "'in' tells a subsystem's active behaviour: SUBSYSTEM in BEHAVIOUR"
                + (" (SUBSYSTEM is AGENT.SUBSYSTEM)" if self.multi else ""),
                node,
                did_you_mean(key, list(self.subs)) if key else None,
            )
        sub = self.subs[key]
        items = right.elts if isinstance(right, (ast.Tuple, ast.List, ast.Set)) else [right]
        vtype = behaviours_type(sub)
        active = Var(left.col_offset, Ref("active", sub.key, None, vtype))
        options = []
        for item in items:
            if not isinstance(item, ast.Name) or item.id not in sub.behaviours:
                shown = ast.unparse(item) if isinstance(item, ast.AST) else str(item)
                raise self.error(
                    f"{sub.key} has no behaviour '{shown}'",
                    item,
                    did_you_mean(shown, list(sub.behaviours))
                    or f"its behaviours: {', '.join(sub.behaviours)}",
                )
            options.append(Cmp(node.col_offset, "==", active, Lit(item.col_offset, item.id, vtype)))
        out: Node = options[0] if len(options) == 1 else Or(node.col_offset, tuple(options))
        return Not(node.col_offset, out) if negated else out


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _vtype(node: Node) -> ValueType:
    if isinstance(node, Var):
        return node.ref.vtype
    if isinstance(node, Lit):
        return node.vtype
    return getattr(node, "vtype", BOOL)


def _type(node: Node) -> str:
    return _vtype(node).kind


def parse_property(text: str | bool, system: ir.System) -> Node:
    """The bound condition of a property; ExprError (with a 0-based column) when refused."""
    return _parse(text, _Binder(system))


def parse_contract(
    text: str, ports: dict[str, ValueType], params: dict[str, object] | None = None
) -> Node:
    """A block's `ensures`: a condition over its ports (and parameters, as their values),
    with + and - besides the predicate language; ExprError when refused."""
    return _parse(text, _Binder(None, ports, params))


def _parse(text: str | bool, binder: _Binder) -> Node:
    if isinstance(text, bool):
        return Lit(0, text, BOOL)
    if not isinstance(text, str) or not text.strip():
        raise ExprError('a property is a condition, e.g. "not (c1 in Pick and STATUS == BUSY)"')
    if len(text) > MAX_LENGTH:
        raise ExprError(f"property longer than {MAX_LENGTH} characters")
    stripped = text.strip()
    lead = len(text) - len(text.lstrip())
    try:
        tree = ast.parse(stripped, mode="eval")
    except SyntaxError as exc:
        col = (exc.offset - 1 if exc.offset else len(stripped)) + lead
        raise ExprError(f"syntax error in property: {exc.msg}", col) from None
    except (ValueError, MemoryError, RecursionError):
        raise ExprError("property cannot be parsed") from None
    if not stripped.isascii():
        raise ExprError("a property is written in ASCII")
    for n in ast.walk(tree):
        name = n.id if isinstance(n, ast.Name) else n.attr if isinstance(n, ast.Attribute) else ""
        if name.startswith("_"):
            raise ExprError(
                f"name '{name}' is not allowed: names starting with '_' are private",
                getattr(n, "col_offset", 0) + lead,
            )
    try:
        node = binder.boolean(tree.body)
    except ExprError as exc:
        exc.col += lead
        raise
    except RecursionError:
        raise ExprError("property nested too deeply") from None
    return node


def names_read(node: Node) -> list[Ref]:
    """Every name a property reads, in order, without repeats."""
    seen: dict[tuple, Ref] = {}
    for n in walk(node):
        if isinstance(n, Var):
            seen.setdefault((n.ref.kind, n.ref.name, n.ref.field), n.ref)
    return list(seen.values())
