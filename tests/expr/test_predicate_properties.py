"""Property tests of the predicate language: evaluation, proofs and rendering agree with Python."""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import z3
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.expr.bound import Scope, bind, compile_predicate
from redcube.expr.parse import Node, parse_predicate
from redcube.expr.proofs import Budget, Prover, Situation, Unknown, check_selection, satisfiable
from redcube.expr.render import to_latex, to_unicode
from redcube.expr.smt import Vocabulary, encode
from redcube.spec.types import ValueType

MODES = ("FREE", "BUSY", "DONE")
KINDS = ("RED", "BLUE")
SCOPE = Scope(
    memory={
        "a": ValueType("bool"),
        "b": ValueType("bool"),
        "mode": ValueType("enum", values=MODES),
        "n": ValueType("int"),
        "m": ValueType("int"),
        "d": ValueType("float", unit="m"),
    },
    inputs={
        "x_r": {"kind": ValueType("enum", values=KINDS), "count": ValueType("int")},
        "x_e": {"ok": ValueType("bool")},
    },
)
INTS = st.integers(-3, 6)


def _int_term() -> st.SearchStrategy[str]:
    return st.sampled_from(["n", "m", "steps", "x_r.count"])


def _cmp_op() -> st.SearchStrategy[str]:
    return st.sampled_from(["==", "!=", "<", "<=", ">", ">="])


ENUM_ATOMS = st.one_of(
    st.builds(
        lambda op, v: f"mode {op} {v}", st.sampled_from(["==", "!="]), st.sampled_from(MODES)
    ),
    st.builds(lambda v: f"{v} == mode", st.sampled_from(MODES)),
    st.builds(lambda v: f"mode != '{v}'", st.sampled_from(MODES)),
    st.builds(
        lambda op, v: f"x_r.kind {op} {v}", st.sampled_from(["==", "!="]), st.sampled_from(KINDS)
    ),
)
INT_ATOMS = st.one_of(
    st.builds(lambda x, op, k: f"{x} {op} {k}", _int_term(), _cmp_op(), INTS),
    st.builds(lambda k, op, x: f"{k} {op} {x}", INTS, _cmp_op(), _int_term()),
    st.builds(lambda x, op, y: f"{x} {op} {y}", _int_term(), _cmp_op(), _int_term()),
    st.builds(lambda lo, x, hi: f"{lo} < {x} <= {hi}", INTS, _int_term(), INTS),
    st.builds(lambda op, k: f"d {op} {k}", _cmp_op(), st.sampled_from(["0.25", "-1.5", "2", "0"])),
)
BOOL_ATOMS = st.one_of(
    st.sampled_from(["a", "b", "x_e.ok", "true", "false", "True", "new(x_r)", "new(x_e)"]),
    st.builds(
        lambda x, op, y: f"{x} {op} {y}",
        st.sampled_from(["a", "b", "x_e.ok"]),
        st.sampled_from(["==", "!="]),
        st.sampled_from(["a", "b", "true", "false"]),
    ),
)
ATOMS = st.one_of(BOOL_ATOMS, ENUM_ATOMS, INT_ATOMS)


def _wrap(text: str, parens: bool) -> str:
    return f"({text})" if parens else text


FORMULAS = st.recursive(
    ATOMS,
    lambda inner: st.one_of(
        st.builds(lambda x, p: "not " + _wrap(x, p), inner, st.booleans()),
        st.builds(
            lambda xs, op, ps: f" {op} ".join(_wrap(x, p) for x, p in zip(xs, ps, strict=False)),
            st.lists(inner, min_size=2, max_size=3),
            st.sampled_from(["and", "or"]),
            st.lists(st.booleans(), min_size=3, max_size=3),
        ),
    ),
    max_leaves=8,
)


@dataclass
class World:
    """One situation: a value for every name the formulas may read."""

    a: bool
    b: bool
    mode: str
    n: int
    m: int
    d: float
    steps: int
    kind: str
    count: int
    ok: bool
    fresh_r: bool
    fresh_e: bool

    def ctx(self) -> SimpleNamespace:
        return SimpleNamespace(
            memory={
                "a": self.a,
                "b": self.b,
                "mode": self.mode,
                "n": self.n,
                "m": self.m,
                "d": self.d,
            },
            inputs={"x_r": {"kind": self.kind, "count": self.count}, "x_e": {"ok": self.ok}},
            fresh={"x_r": self.fresh_r, "x_e": self.fresh_e},
            steps=self.steps,
            t=0.0,
            locals={},
        )

    def python(self, text: str) -> bool:
        """Python's own reading of the same text, names given by a dict."""
        x_r = SimpleNamespace(kind=self.kind, count=self.count, fresh=self.fresh_r)
        x_e = SimpleNamespace(ok=self.ok, fresh=self.fresh_e)
        names: dict[str, Any] = {
            "a": self.a,
            "b": self.b,
            "mode": self.mode,
            "n": self.n,
            "m": self.m,
            "d": self.d,
            "steps": self.steps,
            "x_r": x_r,
            "x_e": x_e,
            "true": True,
            "false": False,
            "new": lambda buf: buf.fresh,
            **{v: v for v in MODES + KINDS},
        }
        return bool(eval(text, {"__builtins__": {}}, names))  # noqa: S307 (the test's oracle)

    def values(self) -> dict[str, Any]:
        """Every name with its value, as the solver's translation reads them."""
        return {
            "a": self.a,
            "b": self.b,
            "mode": self.mode,
            "n": self.n,
            "m": self.m,
            "d": self.d,
            "steps": self.steps,
            "x_r.kind": self.kind,
            "x_r.count": self.count,
            "x_e.ok": self.ok,
        }

    def solver_value(self, node: Node) -> bool:
        """The predicate's SMT formula with this world's values put in, simplified by z3."""
        vocab = Vocabulary()
        values = self.values()
        fresh = {"x_r": self.fresh_r, "x_e": self.fresh_e}
        formula = encode(
            node,
            vocab,
            lambda v: vocab.value(v.ref.vtype, values[v.ref.dotted]),
            lambda buf: vocab.value(ValueType("bool"), fresh[buf]),
        )
        result = z3.simplify(formula)
        assert z3.is_true(result) or z3.is_false(result), result
        return z3.is_true(result)


WORLDS = st.builds(
    World,
    st.booleans(),
    st.booleans(),
    st.sampled_from(MODES),
    INTS,
    INTS,
    st.sampled_from([-2.0, -1.5, 0.0, 0.1, 0.25, 1.0, 2.0, 3.5]),
    st.integers(0, 6),
    st.sampled_from(KINDS),
    INTS,
    st.booleans(),
    st.booleans(),
    st.booleans(),
)


def _compile(text: str) -> tuple[Node, Any]:
    node = bind(parse_predicate(text), SCOPE)
    return node, compile_predicate(node)


@settings(max_examples=200, deadline=None)
@given(FORMULAS, st.lists(WORLDS, min_size=1, max_size=4))
def test_evaluation_agrees_with_python(text: str, worlds: list[World]) -> None:
    node, predicate = _compile(text)
    for w in worlds:
        got = predicate(w.ctx())
        assert isinstance(got, bool)
        assert got == w.python(text), text
        assert w.solver_value(node) == got, text


def _from_unicode(text: str) -> str:
    for uni, py in (
        ("¬", " not "),
        (" ∧ ", " and "),
        (" ∨ ", " or "),
        (" ≠ ", " != "),
        (" ≤ ", " <= "),
        (" ≥ ", " >= "),
        (" = ", " == "),
    ):
        text = text.replace(uni, py)
    return text


@settings(max_examples=200, deadline=None)
@given(FORMULAS, st.lists(WORLDS, min_size=1, max_size=4))
def test_unicode_form_reparses_to_an_equivalent_predicate(text: str, worlds: list[World]) -> None:
    node, predicate = _compile(text)
    unicode = to_unicode(node)
    assert not any(op in unicode for op in ("==", "!=", "<=", ">=", " and ", " or ", "not "))
    again, predicate_again = _compile(_from_unicode(unicode))
    assert to_unicode(again) == unicode
    for w in worlds:
        assert predicate_again(w.ctx()) == predicate(w.ctx()), (text, unicode)


@settings(max_examples=100, deadline=None)
@given(FORMULAS)
def test_latex_form_is_balanced(text: str) -> None:
    latex = to_latex(bind(parse_predicate(text), SCOPE), {"x_r": "{}^{c}x_{r}"})
    assert latex.count("\\left(") == latex.count("\\right)")
    assert latex.count("{") == latex.count("}")
    assert "?" not in latex and "==" not in latex


# -- the selection proofs against brute force ----------------------------------------

FINITE = st.one_of(
    st.sampled_from(["a", "b", "new(x_r)", "true", "a == b", "n < m", "d < n", "m <= d"]),
    st.builds(
        lambda op, v: f"mode {op} {v}", st.sampled_from(["==", "!="]), st.sampled_from(MODES)
    ),
    st.builds(lambda op, k: f"n {op} {k}", _cmp_op(), INTS),
    st.builds(lambda op, k: f"d {op} {k}", _cmp_op(), st.sampled_from(["0.25", "-1.5", "2", "0"])),
)
CONDITIONS = st.recursive(
    FINITE,
    lambda inner: st.one_of(
        st.builds(lambda x: f"not ({x})", inner),
        st.builds(
            lambda x, y, op: f"({x}) {op} ({y})", inner, inner, st.sampled_from(["and", "or"])
        ),
    ),
    max_leaves=5,
)
D_VALUES = (-2.0, -1.5, -1.0, -0.5, 0.0, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0)
BRUTE = [
    World(a, b, mode, n, m, d, 0, "RED", 0, False, fresh, False)
    for a, b, fresh, mode, n, m, d in itertools.product(
        (False, True), (False, True), (False, True), MODES, range(-4, 8), (-1, 0, 1, 3), D_VALUES
    )
]


def _world_of(situation: Situation, fixed_mode: str | None) -> World:
    """The world a counterexample describes (names it does not mention at their defaults)."""
    v = {name: value for name, value in situation.values}
    d = v.get("d", 0)
    return World(
        v.get("a", False),
        v.get("b", False),
        v.get("mode", fixed_mode or "FREE"),
        v.get("n", 0),
        v.get("m", 0),
        float(d),
        0,
        "RED",
        0,
        False,
        v.get("new(x_r)", False),
        False,
    )


@settings(max_examples=80, deadline=None)
@given(st.lists(CONDITIONS, min_size=1, max_size=4), st.sampled_from([None, *MODES]))
def test_selection_proofs_agree_with_brute_force(texts: list[str], fixed_mode: str | None) -> None:
    compiled = [_compile(t) for t in texts]
    nodes = [n for n, _ in compiled]
    constants = {} if fixed_mode is None else {"mode": (fixed_mode, SCOPE.memory["mode"])}
    verdict = check_selection(Prover(Budget(30.0), constants), nodes)
    worlds = [w for w in BRUTE if fixed_mode is None or w.mode == fixed_mode]
    counts = [sum(p(w.ctx()) for _, p in compiled) for w in worlds]
    # No false "proven": a sampled situation that breaks the rule means no proof.
    if any(c > 1 for c in counts):
        assert verdict.overlap is not None, texts
    if any(c == 0 for c in counts):
        assert verdict.gap is not None, texts
    # Every counterexample is a real situation, in which Python's own evaluation fails too.
    assert not isinstance(verdict.overlap, Unknown) and not isinstance(verdict.gap, Unknown)
    if verdict.overlap is not None:
        situation, holding = verdict.overlap
        ctx = _world_of(situation, fixed_mode).ctx()
        assert [i for i, (_, p) in enumerate(compiled) if p(ctx)] == holding, (texts, situation)
        assert len(holding) > 1
    if verdict.gap is not None:
        ctx = _world_of(verdict.gap, fixed_mode).ctx()
        assert not any(p(ctx) for _, p in compiled), (texts, verdict.gap)


@settings(max_examples=80, deadline=None)
@given(CONDITIONS, st.sampled_from([None, *MODES]))
def test_satisfiable_agrees_with_brute_force(text: str, fixed_mode: str | None) -> None:
    node, predicate = _compile(text)
    constants = {} if fixed_mode is None else {"mode": (fixed_mode, SCOPE.memory["mode"])}
    found = satisfiable(Prover(Budget(30.0), constants), node)
    worlds = [w for w in BRUTE if fixed_mode is None or w.mode == fixed_mode]
    if any(predicate(w.ctx()) for w in worlds):
        assert found is True, text
