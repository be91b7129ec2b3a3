"""Deciding facts about predicates by enumerating the finite domains of their atoms.

An atom is `new(buffer)`, a boolean or enum name, a numeric name compared with literals, or
a pair of numeric names compared with each other. Numeric names get one representative value
for every region their literals cut the number line into, so comparisons against constants
are decided exactly. A pair of numeric names gets the three orders of its two values (<, =,
>), so `x < y` and `x >= y` are proven complementary; but pairs and thresholds are enumerated
independently of each other (`opaque`), and some combinations may be impossible (x < y,
y < z, x > z), so a proof stays sound but may be incomplete: a failure found while an opaque
atom is present is reported as "not provable", a warning, never as an error.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from redcube.expr.bound import _OPS, Lit, Var
from redcube.expr.parse import And, Cmp, New, Node, Not, Or, walk

MAX_ASSIGNMENTS = 1 << 16


@dataclass(frozen=True)
class Atom:
    key: tuple[str, str]  # ("new", buffer) | ("var", dotted) | ("pair", "a, b")
    domain: tuple[Any, ...]  # a pair's domain is the signs of a - b: -1, 0, 1
    opaque: bool = False
    names: tuple[str, ...] = ()  # a pair's two names, in order

    @property
    def label(self) -> str:
        kind, name = self.key
        if kind == "pair":
            return " vs ".join(self.names)
        return f"new({name})" if kind == "new" else name

    def describe(self, value: Any) -> str:
        """`label = value`; for a pair, the order it stands for, e.g. 'x < y'."""
        if self.key[0] == "pair":
            order = "<" if value < 0 else "=" if value == 0 else ">"
            return f"{self.names[0]} {order} {self.names[1]}"
        return f"{self.label} = {value_text(value)}"


def _is_opaque(cmp: Cmp) -> bool:
    """Whether `cmp` compares two numeric names (decided by a pair atom, not by values)."""
    return (
        isinstance(cmp.left, Var) and isinstance(cmp.right, Var) and cmp.left.ref.vtype.is_numeric
    )


def _pair(cmp: Cmp) -> tuple[tuple[str, str], bool]:
    """The pair atom's key for a comparison of two numeric names, and whether it is flipped."""
    a, b = cmp.left.ref.dotted, cmp.right.ref.dotted  # type: ignore[attr-defined]
    return (("pair", f"{a}, {b}"), False) if a <= b else (("pair", f"{b}, {a}"), True)


def atoms_of(nodes: Sequence[Node], fixed: Mapping[str, Any] | None = None) -> list[Atom]:
    """The atoms of the predicates, each with the domain to enumerate."""
    fixed = fixed or {}
    found: dict[tuple[str, str], Atom] = {}
    thresholds: dict[str, set[float]] = {}
    numeric: dict[str, bool] = {}
    for root in nodes:
        for n in walk(root):
            if isinstance(n, New):
                found.setdefault(("new", n.buffer), Atom(("new", n.buffer), (False, True)))
            elif isinstance(n, Cmp) and _is_opaque(n):
                key, _ = _pair(n)
                names = tuple(sorted((n.left.ref.dotted, n.right.ref.dotted)))  # type: ignore[attr-defined]
                domain = (0,) if names[0] == names[1] else (-1, 0, 1)
                found.setdefault(key, Atom(key, domain, opaque=True, names=names))
            elif isinstance(n, Cmp):
                for side, other in ((n.left, n.right), (n.right, n.left)):
                    if (
                        isinstance(side, Var)
                        and side.ref.vtype.is_numeric
                        and isinstance(other, Lit)
                    ):
                        thresholds.setdefault(side.ref.dotted, set()).add(float(other.value))
                        numeric[side.ref.dotted] = side.ref.vtype.kind == "int"
            elif isinstance(n, Var) and not n.ref.vtype.is_numeric:
                vt = n.ref.vtype
                domain = (False, True) if vt.kind == "bool" else tuple(vt.values)
                key = ("var", n.ref.dotted)
                if n.ref.dotted in fixed:
                    domain = (fixed[n.ref.dotted],)
                found.setdefault(key, Atom(key, domain))
    for name, cuts in thresholds.items():
        key = ("var", name)
        domain = (fixed[name],) if name in fixed else _representatives(sorted(cuts), numeric[name])
        found[key] = Atom(key, domain)
    return sorted(found.values(), key=lambda a: (a.key[0] != "new", a.key))


def _representatives(cuts: list[float], integer: bool) -> tuple[float, ...]:
    points: set[float] = set()
    for i, c in enumerate(cuts):
        points.add(c)
        points.add(c - 1 if integer else c - 1.0)
        points.add(c + 1 if integer else c + 1.0)
        if i + 1 < len(cuts) and not integer:
            points.add((c + cuts[i + 1]) / 2)
    if integer:
        points = {p for p in points if float(p).is_integer()}
        for c in cuts:
            if not float(c).is_integer():
                points |= {float(int(c // 1)), float(int(c // 1) + 1)}
    return tuple(sorted(points))


def assignments(atoms: Sequence[Atom]) -> Iterator[dict[tuple[str, str], Any]]:
    keys = [a.key for a in atoms]
    for values in itertools.product(*(a.domain for a in atoms)):
        yield dict(zip(keys, values, strict=True))


def count(atoms: Sequence[Atom]) -> int:
    total = 1
    for a in atoms:
        total *= len(a.domain)
    return total


def evaluate(node: Node, env: Mapping[tuple[str, str], Any]) -> Any:
    """Value of a bound predicate under an assignment of its atoms."""
    if isinstance(node, Lit):
        return node.value
    if isinstance(node, Var):
        return env[("var", node.ref.dotted)]
    if isinstance(node, New):
        return env[("new", node.buffer)]
    if isinstance(node, Not):
        return not evaluate(node.operand, env)
    if isinstance(node, And):
        return all(evaluate(p, env) for p in node.operands)
    if isinstance(node, Or):
        return any(evaluate(p, env) for p in node.operands)
    if isinstance(node, Cmp):
        if _is_opaque(node):
            key, flipped = _pair(node)
            sign = -env[key] if flipped else env[key]
            return bool(_OPS[node.op](sign, 0))
        return bool(_OPS[node.op](evaluate(node.left, env), evaluate(node.right, env)))
    raise TypeError(f"not a bound predicate: {node!r}")


def value_text(value: Any) -> str:
    """A value as predicates write it: true/false, 3 rather than 3.0, FREE."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    if isinstance(value, float):
        return f"{value:.12g}"  # 0.8 - 1 is -0.19999999999999996, in the same region as -0.2
    return str(value)


def describe(env: Mapping[tuple[str, str], Any], atoms: Sequence[Atom]) -> str:
    """An assignment as text, e.g. 'new(x_r) = false, STATUS = BUSY'."""
    return ", ".join(a.describe(env[a.key]) for a in atoms if a.key in env)


@dataclass
class SelectionVerdict:
    """Result of checking that exactly one of a set of conditions holds in every situation.

    A failure is *certain* when it does not depend on the opaque atoms (comparisons between
    two numeric names): it holds whatever their values, so it holds in a real situation.
    A certain failure's assignment leaves the opaque atoms out.
    """

    atoms: list[Atom]
    checked: int
    overlap: tuple[dict, list[int]] | None = None  # assignment, indices that hold
    gap: dict | None = None  # assignment where none holds
    too_many: bool = False
    overlap_certain: bool = False
    gap_certain: bool = False

    @property
    def proven(self) -> bool:
        return not self.too_many and self.overlap is None and self.gap is None

    @property
    def uncertain(self) -> bool:
        """Whether a failure found may be an artefact of opaque comparisons."""
        return (self.overlap is not None and not self.overlap_certain) or (
            self.gap is not None and not self.gap_certain
        )


def check_selection(
    conditions: Sequence[Node], fixed: Mapping[str, Any] | None = None
) -> SelectionVerdict:
    """Mutual exclusion and exhaustiveness of `conditions`, by enumeration.

    The plain atoms are enumerated outside, the opaque ones inside, so each failure can be
    told certain (it holds for every value of the opaque atoms) or not.
    """
    atoms = atoms_of(conditions, fixed)
    verdict = SelectionVerdict(atoms, 0)
    if count(atoms) > MAX_ASSIGNMENTS:
        verdict.too_many = True
        return verdict
    plain = [a for a in atoms if not a.opaque]
    opaque = [a for a in atoms if a.opaque]
    for outer in assignments(plain):
        always: set[int] | None = None  # conditions holding whatever the opaque atoms are
        never_any = True
        for inner in assignments(opaque):
            env = {**outer, **inner}
            verdict.checked += 1
            holding = [i for i, c in enumerate(conditions) if evaluate(c, env)]
            always = set(holding) if always is None else always & set(holding)
            never_any = never_any and not holding
            if len(holding) > 1 and verdict.overlap is None:
                verdict.overlap = (env, holding)
            if not holding and verdict.gap is None:
                verdict.gap = env
        if always is not None and len(always) > 1 and not verdict.overlap_certain:
            verdict.overlap = (dict(outer), sorted(always))
            verdict.overlap_certain = True
        if never_any and not verdict.gap_certain:
            verdict.gap = dict(outer)
            verdict.gap_certain = True
    return verdict


def satisfiable(node: Node, fixed: Mapping[str, Any] | None = None) -> bool | None:
    """Whether some assignment makes `node` true (None when too large to enumerate)."""
    atoms = atoms_of([node], fixed)
    if count(atoms) > MAX_ASSIGNMENTS:
        return None
    return any(evaluate(node, env) for env in assignments(atoms))
