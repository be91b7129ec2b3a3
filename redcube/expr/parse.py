"""Parsing predicates with an allowlist of Python expression nodes.

A predicate is parsed by `ast.parse(mode="eval")` and accepted only if every node is one of:
boolean operators, `not`, comparisons, names, `buffer.field`, numeric/boolean/string
constants (negative numbers too), and calls of the predicate functions `new(buffer)`. Anything
else (other calls, subscripts, lambdas, dunders, arithmetic) is refused with its column,
before anything is evaluated. The result is a small tree of frozen nodes; names stay
unresolved until `redcube.expr.bound` binds them against a subsystem's declarations.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TypeVar

MAX_LENGTH = 2000


class ExprError(Exception):
    """A predicate is malformed or refers to something it may not; `col` is 0-based."""

    def __init__(self, message: str, col: int = 0, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.col = col
        self.hint = hint


@dataclass(frozen=True)
class Node:
    col: int

    @property
    def parts(self) -> tuple[Node, ...]:
        """The nodes this one is made of, left to right (none for a leaf): the one place
        the tree's shape is known, so `walk` and `fold` serve every pass over it."""
        return ()


@dataclass(frozen=True)
class Const(Node):
    value: bool | int | float | str


@dataclass(frozen=True)
class Name(Node):
    """A name, or `buffer.field` when `field` is set."""

    name: str
    field: str | None = None

    @property
    def dotted(self) -> str:
        return f"{self.name}.{self.field}" if self.field else self.name


@dataclass(frozen=True)
class New(Node):
    buffer: str


@dataclass(frozen=True)
class Not(Node):
    operand: Node

    @property
    def parts(self) -> tuple[Node, ...]:
        return (self.operand,)


@dataclass(frozen=True)
class And(Node):
    operands: tuple[Node, ...]

    @property
    def parts(self) -> tuple[Node, ...]:
        return self.operands


@dataclass(frozen=True)
class Or(Node):
    operands: tuple[Node, ...]

    @property
    def parts(self) -> tuple[Node, ...]:
        return self.operands


@dataclass(frozen=True)
class Cmp(Node):
    op: str  # one of == != < <= > >=
    left: Node
    right: Node

    @property
    def parts(self) -> tuple[Node, ...]:
        return (self.left, self.right)


def walk(node: Node) -> Iterator[Node]:
    """Every node of a predicate tree, parents before children, left to right."""
    yield node
    for part in node.parts:
        yield from walk(part)


T = TypeVar("T")


def fold(node: Node, visit: Callable[[Node, list[T]], T]) -> T:
    """The tree's value bottom-up: `visit(n, values)` gets each node with the values of its
    parts (compiling, rendering and translating to the solver are folds)."""
    return visit(node, [fold(part, visit) for part in node.parts])


_CMP = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}
_REFUSED_CMP = {ast.In: "in", ast.NotIn: "not in", ast.Is: "is", ast.IsNot: "is not"}
FUNCTIONS = ("new",)
_CONSTANT_NAMES = {"true": True, "false": False, "True": True, "False": False}


def parse_predicate(text: str) -> Node:
    """Parse a predicate string into a node tree; ExprError (with column) when refused."""
    if not isinstance(text, str):
        raise ExprError("a condition must be a string", 0)
    if len(text) > MAX_LENGTH:
        raise ExprError(f"condition longer than {MAX_LENGTH} characters", 0)
    if not text.strip():
        raise ExprError("empty condition", 0, hint="write 'true' for a condition that always holds")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        lead = len(text) - len(text.lstrip())
        if not exc.offset:  # Python places input that ends too early at offset 0
            raise ExprError(
                "syntax error in condition: it ends too early",
                lead + len(text.strip()),
                hint="something is missing at the end, e.g. the right side of a comparison",
            ) from None
        raise ExprError(f"syntax error in condition: {exc.msg}", exc.offset - 1 + lead) from None
    except (ValueError, MemoryError, RecursionError):
        raise ExprError("condition cannot be parsed", 0) from None
    cols = _Cols(text.strip(), len(text) - len(text.lstrip()))
    _refuse_non_ascii_names(tree, text.strip(), cols)
    _refuse_private(tree, cols)
    try:
        return _convert(tree.body, cols)
    except RecursionError:
        raise ExprError("condition nested too deeply", 0) from None


@dataclass(frozen=True)
class _Cols:
    """Maps `ast`'s UTF-8 byte offsets in the stripped text to 0-based columns of the original."""

    text: str
    shift: int

    def __call__(self, byte_offset: int) -> int:
        if self.text.isascii():
            return byte_offset + self.shift
        head = self.text.encode("utf-8")[:byte_offset].decode("utf-8", errors="ignore")
        return len(head) + self.shift


def _refuse_non_ascii_names(tree: ast.AST, text: str, cols: _Cols) -> None:
    """Refuse names with letters outside ASCII. Python folds look-alikes (a full-width 'ｘ'
    is read as 'x'), so without this a condition could name a field other than the one it
    shows; the spec's own names are ASCII."""
    if text.isascii():
        return
    found: list[tuple[int, str]] = []
    for n in ast.walk(tree):
        if isinstance(n, ast.Name | ast.Attribute):
            segment = ast.get_source_segment(text, n) or ""
            if not segment.isascii():
                word = next(w for w in segment.replace(".", " ").split() if not w.isascii())
                found.append((cols(n.col_offset) + segment.index(word), word))
    if found:
        col, word = min(found)
        raise ExprError(
            f"name '{word}' has letters outside ASCII",
            col,
            hint="names are ASCII letters, digits and '_', as the spec declares them",
        )


def _refuse_private(tree: ast.AST, cols: _Cols) -> None:
    """Refuse dunder names and private attributes wherever they are, before anything else."""
    found: list[tuple[int, str]] = []
    for n in ast.walk(tree):
        if isinstance(n, ast.Name) and n.id.startswith("__"):
            found.append((cols(n.col_offset), n.id))
        elif isinstance(n, ast.Attribute) and n.attr.startswith("_"):
            end = getattr(n, "end_col_offset", None)
            col = cols(end) - len(n.attr) if end is not None else cols(n.col_offset)
            found.append((col, n.attr))
    if found:
        col, name = min(found)
        raise ExprError(f"name '{name}' is not allowed: names starting with '_' are private", col)


def _convert(node: ast.AST, cols: _Cols) -> Node:
    col = cols(getattr(node, "col_offset", 0))
    if isinstance(node, ast.BoolOp):
        parts = tuple(_convert(v, cols) for v in node.values)
        return And(col, parts) if isinstance(node.op, ast.And) else Or(col, parts)
    if isinstance(node, ast.UnaryOp):
        if isinstance(node.op, ast.Not):
            return Not(col, _convert(node.operand, cols))
        if isinstance(node.op, ast.USub) and _is_number(node.operand):
            return _number(-node.operand.value, col)  # type: ignore[attr-defined]
        raise ExprError("only 'not' and a minus sign before a number are allowed here", col)
    if isinstance(node, ast.Compare):
        return _compare(node, col, cols)
    if isinstance(node, ast.Name):
        if node.id.startswith("__"):
            raise ExprError(f"name '{node.id}' is not allowed", col)
        if node.id in _CONSTANT_NAMES:
            return Const(col, _CONSTANT_NAMES[node.id])
        return Name(col, node.id)
    if isinstance(node, ast.Attribute):
        if not isinstance(node.value, ast.Name) or node.attr.startswith("_"):
            raise ExprError("attribute access is allowed only as buffer.field", col)
        return Name(col, node.value.id, node.attr)
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return _number(value, col)
        if isinstance(value, (bool, str)):
            return Const(col, value)
        raise ExprError(f"constant {node.value!r} is not allowed", col)
    if isinstance(node, ast.Call):
        return _call(node, col)
    raise ExprError(_describe(node) + " is not allowed in a condition", col, hint=_ALLOWED)


def _number(value: int | float, col: int) -> Const:
    """A number of a condition, refused when out of range (as YAML's numbers are)."""
    if isinstance(value, int) and abs(value) >= 2**63:
        raise ExprError("integer out of range: a number in a condition is below 2^63 in size", col)
    if isinstance(value, float) and not math.isfinite(value):
        raise ExprError(
            "number out of range: a number in a condition must be finite",
            col,
            hint="the largest float is about 1.8e308",
        )
    return Const(col, value)


_ALLOWED = (
    "allowed: not, and, or, parentheses, == != < <= > >=, names, buffer.field, numbers, new(buffer)"
)


def _compare(node: ast.Compare, col: int, cols: _Cols) -> Node:
    operands = [node.left, *node.comparators]
    pairs: list[Node] = []
    for op, left, right in zip(node.ops, operands, operands[1:], strict=False):
        if type(op) not in _CMP:
            word = _REFUSED_CMP.get(type(op), type(op).__name__)
            raise ExprError(f"operator '{word}' is not allowed", col, hint=_ALLOWED)
        pairs.append(Cmp(col, _CMP[type(op)], _convert(left, cols), _convert(right, cols)))
    return pairs[0] if len(pairs) == 1 else And(col, tuple(pairs))


def _call(node: ast.Call, col: int) -> Node:
    if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
        what = (
            f"'{node.func.id}()'" if isinstance(node.func, ast.Name) else "a method or expression"
        )
        raise ExprError(
            f"calling {what} is not allowed: the only predicate function is new(buffer)",
            col,
            hint=_ALLOWED,
        )
    if node.keywords or len(node.args) != 1 or not isinstance(node.args[0], ast.Name):
        raise ExprError("new() takes exactly one input buffer name", col)
    return New(col, node.args[0].id)


def _is_number(node: ast.AST) -> bool:
    return (
        isinstance(node, ast.Constant)
        and isinstance(node.value, (int, float))
        and not isinstance(node.value, bool)
    )


def _describe(node: ast.AST) -> str:
    names = {
        ast.BinOp: "arithmetic",
        ast.Subscript: "indexing",
        ast.Lambda: "a lambda",
        ast.IfExp: "a conditional expression",
        ast.List: "a list",
        ast.Tuple: "a tuple",
        ast.Dict: "a dict",
        ast.Set: "a set",
        ast.ListComp: "a comprehension",
        ast.GeneratorExp: "a generator",
        ast.NamedExpr: "an assignment expression",
        ast.JoinedStr: "an f-string",
        ast.Starred: "unpacking",
        ast.Await: "await",
        ast.Yield: "yield",
    }
    return names.get(type(node), f"'{type(node).__name__}'")
