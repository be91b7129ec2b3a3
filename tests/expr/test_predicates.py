"""The predicate language, case by case: what parses, what is refused and where, how it renders."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from redcube.expr.bound import Scope, bind, compile_predicate
from redcube.expr.parse import And, Cmp, Const, ExprError, Name, New, Not, Or, parse_predicate
from redcube.expr.proofs import (
    DEFAULT_TIMEOUT_S,
    Budget,
    Prover,
    Selection,
    Situation,
    Unknown,
    check_selection,
    satisfiable,
    time_limit,
    time_limit_s,
)
from redcube.expr.render import to_latex, to_unicode
from redcube.spec.types import ValueType

SCOPE = Scope(
    memory={
        "STATUS": ValueType("enum", values=("FREE", "BUSY")),
        "w": ValueType("float", unit="m"),
        "n_d": ValueType("int"),
        "ok": ValueType("bool"),
        "T": ValueType("pose"),
    },
    inputs={"x_r": {"w": ValueType("float", unit="m")}, "x_c": {"n_d": ValueType("int")}},
)


def _bind(text: str):  # noqa: ANN202
    return bind(parse_predicate(text), SCOPE)


def test_the_seed_conditions_parse_to_nodes() -> None:
    node = parse_predicate("not new(x_r) and STATUS == FREE")
    assert node == And(
        0, (Not(0, New(4, "x_r")), Cmp(17, "==", Name(17, "STATUS"), Name(27, "FREE")))
    )
    assert parse_predicate("x_c.n_d") == Name(0, "x_c", "n_d")
    assert parse_predicate("true") == Const(0, True) and parse_predicate("False") == Const(0, False)
    assert parse_predicate("a or b or c") == Or(0, (Name(0, "a"), Name(5, "b"), Name(10, "c")))
    assert parse_predicate("w < -0.5").right == Const(4, -0.5)  # type: ignore[attr-defined]


def test_chained_comparisons_are_conjunctions() -> None:
    assert parse_predicate("0 < n_d <= 10") == And(
        0, (Cmp(0, "<", Const(0, 0), Name(4, "n_d")), Cmp(0, "<=", Name(4, "n_d"), Const(11, 10)))
    )


REFUSED = [
    (
        "__import__('os')",
        0,
        "name '__import__' is not allowed: names starting with '_' are private",
    ),
    ("x_r.__class__", 4, "name '__class__' is not allowed"),
    ("ok and x_r._w", 11, "name '_w' is not allowed"),
    ("a.b.c", 0, "attribute access is allowed only as buffer.field"),
    (
        "len(x_r) > 0",
        0,
        "calling 'len()' is not allowed: the only predicate function is new(buffer)",
    ),
    ("x_r.w.real() > 0", 0, "calling a method or expression is not allowed"),
    ("new(x_r, x_c)", 0, "new() takes exactly one input buffer name"),
    ("new(x_r.w)", 0, "new() takes exactly one input buffer name"),
    ("new(buffer=x_r)", 0, "new() takes exactly one input buffer name"),
    ("w + 1 > 2", 0, "arithmetic is not allowed in a condition"),
    ("ok and T[0] == 1", 7, "indexing is not allowed in a condition"),
    ("(lambda: 1)()", 0, "calling a method or expression is not allowed"),
    ("ok if ok else ok", 0, "a conditional expression is not allowed"),
    ("w in x_r", 0, "operator 'in' is not allowed"),
    ("ok is True", 0, "operator 'is' is not allowed"),
    ("-w < 0", 0, "only 'not' and a minus sign before a number are allowed here"),
    ("~ok", 0, "only 'not' and a minus sign before a number are allowed here"),
    ("w == None", 5, "constant None is not allowed"),
    ("[ok]", 0, "a list is not allowed in a condition"),
    ("f'{ok}'", 0, "an f-string is not allowed in a condition"),
    ("(n := 1)", 1, "an assignment expression is not allowed in a condition"),
    ("ok and", 6, "syntax error in condition: it ends too early"),
    ("ok ok", 3, "syntax error in condition: invalid syntax"),
    ("   ", 0, "empty condition"),
    ("x" * 2001, 0, "condition longer than 2000 characters"),
]


@pytest.mark.parametrize(("text", "col", "message"), REFUSED, ids=[r[2][:30] for r in REFUSED])
def test_refused_before_anything_runs(text: str, col: int, message: str) -> None:
    with pytest.raises(ExprError) as info:
        parse_predicate(text)
    assert info.value.col == col
    assert info.value.message.startswith(message)


def test_columns_count_characters_not_bytes() -> None:
    with pytest.raises(ExprError) as info:
        parse_predicate("x == 'ñandú' and w * 2 > 1")
    assert info.value.col == 17


@pytest.mark.parametrize(
    ("text", "col", "word"),
    [("ｘ_R > 1", 0, "ｘ_R"), ("ok and new(ｂ)", 11, "ｂ"), ("  b.ｆ == 1", 4, "ｆ"), ("ñandú", 0, "ñandú")],
)
def test_names_outside_ascii_are_refused_where_they_are(text: str, col: int, word: str) -> None:
    # Python reads a full-width 'ｘ' as 'x': the condition would name a field it does not show
    with pytest.raises(ExprError) as info:
        parse_predicate(text)
    assert info.value.message == f"name '{word}' has letters outside ASCII"
    assert info.value.col == col


def test_leading_spaces_shift_columns() -> None:
    with pytest.raises(ExprError) as info:
        parse_predicate("  ok and w + 1 > 2")
    assert info.value.col == 9


BIND_ERRORS = [
    ("STATUS == DONE", 10, "'DONE' is not a value of enum{FREE, BUSY}", "its values: FREE, BUSY"),
    ("STATUS == 'DONE'", 10, "'DONE' is not a value of enum{FREE, BUSY}", "its values: FREE, BUSY"),
    ("STATUS == BUZY", 10, "'BUZY' is not a value of enum{FREE, BUSY}", "did you mean 'BUSY'?"),
    ("STATSU == FREE", 0, "unknown name 'STATSU'", "did you mean 'STATUS'?"),
    ("FREE", 0, "enum value 'FREE' must be compared with an enum", None),
    ("STATUS == 1", 0, "cannot compare enum{FREE, BUSY} with int", None),
    (
        "STATUS < FREE",
        0,
        "'<' needs numbers; enum{FREE, BUSY} values compare only with == and !=",
        None,
    ),
    ("w < t", 0, "cannot compare float [m] with float [s]: the units differ", None),
    ("ok == 1", 0, "cannot compare bool with int", None),
    ("T == T", 0, "cannot compare pose with pose", None),
    ("n_d", 0, "a condition must be true or false, not int", None),
    ("not w", 4, "expected a condition (true/false) here, found float [m]", None),
    ("x_r", 0, "'x_r' is an input buffer, not a value", "use new(x_r) or x_r.FIELD"),
    ("x_r.width > 0", 0, "input buffer 'x_r' has no field 'width'", None),
    ("x_q.w > 0", 0, "'x_q' is not an input buffer", "did you mean 'x_r'?"),
    ("new(STATUS)", 0, "new() needs an input buffer; 'STATUS' is not one", None),
    ("new(x_e)", 0, "new() needs an input buffer; 'x_e' is not one", "did you mean 'x_r'?"),
    ("'FREE'", 0, "string 'FREE' can be compared only with an enum", None),
]


@pytest.mark.parametrize(
    ("text", "col", "message", "hint"), BIND_ERRORS, ids=[b[0] for b in BIND_ERRORS]
)
def test_names_and_types_are_checked(text: str, col: int, message: str, hint: str | None) -> None:
    with pytest.raises(ExprError) as info:
        _bind(text)
    assert (info.value.col, info.value.message) == (col, message)
    if hint is not None:
        assert info.value.hint == hint


def _ctx(**memory: object) -> SimpleNamespace:
    mem = {"STATUS": "FREE", "w": 0.0, "n_d": 10, "ok": False, "T": None, **memory}
    return SimpleNamespace(
        memory=mem,
        inputs={"x_r": {"w": 0.02}, "x_c": {"n_d": 10}},
        fresh={"x_r": True, "x_c": False},
        steps=3,
        t=0.25,
        locals={},
    )


@pytest.mark.parametrize(
    ("text", "memory", "expected"),
    [
        ("new(x_r) and STATUS == FREE", {}, True),
        ("not new(x_r) and STATUS == FREE", {}, False),
        ("STATUS == BUSY", {"STATUS": "BUSY"}, True),
        ("FREE != STATUS", {}, False),
        ("steps >= x_c.n_d", {}, False),
        ("steps < n_d and t > 0.2", {}, True),
        ("x_r.w > 0.01", {}, True),
        ("ok == false", {}, True),
        ("not (ok or new(x_c))", {}, True),
    ],
)
def test_compiled_predicates_read_the_context(text: str, memory: dict, expected: bool) -> None:
    assert compile_predicate(_bind(text))(_ctx(**memory)) is expected


@pytest.mark.parametrize(
    ("text", "unicode", "latex"),
    [
        (
            "not new(x_r) and STATUS == FREE",
            "¬new(x_r) ∧ STATUS = FREE",
            r"\neg \mathrm{new}({}^{c}x_{r}) \land \mathit{STATUS} = \mathrm{FREE}",
        ),
        ("STATUS == BUSY", "STATUS = BUSY", r"\mathit{STATUS} = \mathrm{BUSY}"),
        ("steps >= x_c.n_d", "steps ≥ x_c.n_d", r"\mathit{steps} \geq \mathit{x\_c.n\_d}"),
        (
            "not (ok or w != 0.5)",
            "¬(ok ∨ w ≠ 0.5)",
            r"\neg \left(\mathit{ok} \lor \mathit{w} \neq 0.5\right)",
        ),
        (
            "(ok or w <= 1) and ok",
            "(ok ∨ w ≤ 1) ∧ ok",
            r"\left(\mathit{ok} \lor \mathit{w} \leq 1\right) \land \mathit{ok}",
        ),
        ("not ok == true", "¬(ok = true)", r"\neg \left(\mathit{ok} = \mathrm{true}\right)"),
        (
            "(ok and ok) == (w < 1)",
            "(ok ∧ ok) = (w < 1)",
            r"\left(\mathit{ok} \land \mathit{ok}\right) = \left(\mathit{w} < 1\right)",
        ),
    ],
)
def test_rendering(text: str, unicode: str, latex: str) -> None:
    node = _bind(text)
    assert to_unicode(node) == unicode
    assert to_latex(node, {"x_r": "{}^{c}x_{r}"}) == latex


def _prover(period_ms: int | None = None, seconds: float = 30.0, **fixed: object) -> Prover:
    constants = {n: (v, SCOPE.memory[n]) for n, v in fixed.items()}
    return Prover(Budget(seconds), constants, period_ms)


def _verdict(*texts: str, **fixed: object) -> Selection:
    return check_selection(_prover(**fixed), [_bind(t) for t in texts])


def _text(found: object) -> str:
    assert isinstance(found, Situation), found
    return found.text()


def test_the_seed_c1_conditions_are_proven() -> None:
    v = _verdict("not new(x_r) and STATUS == FREE", "new(x_r) and STATUS == FREE", "STATUS == BUSY")
    assert v.proven
    assert [a.label for a in v.atoms] == ["new(x_r)", "STATUS"]


def test_thresholds_are_decided_exactly() -> None:
    assert _verdict("w < 0.5", "w >= 0.5").proven
    gap = _verdict("w < 0.5", "w > 0.5")
    assert gap.overlap is None and _text(gap.gap) == "w = 0.5"
    assert _verdict("n_d <= 2", "n_d >= 3").proven  # no integer between 2 and 3
    assert _verdict("n_d < 2.5", "n_d > 2.5").proven
    assert _text(_verdict("w <= 2", "w >= 3").gap) == "w = 2.5"  # a float can be 2.5
    assert _text(_verdict("w < 0.1", "w > 0.1").gap) == "w = 0.1"  # read as 1/10 exactly


def test_a_pair_of_numeric_names_is_decided_by_value() -> None:
    assert _verdict("steps < x_c.n_d", "steps >= x_c.n_d").proven
    assert _verdict("steps < x_c.n_d", "x_c.n_d <= steps").proven
    gap = _verdict("steps < x_c.n_d", "steps > x_c.n_d")
    assert _text(gap.gap) == "steps = 0, x_c.n_d = 0"
    # What the enumeration could only call "not provable": these three partition the plane.
    assert _verdict(
        "w < x_r.w and x_r.w < 0", "w >= 0", "w < 0 and not (w < x_r.w and x_r.w < 0)"
    ).proven
    # Orders chain: n < m and m < k exclude k <= n, which the enumeration could not see.
    chain = _verdict("n_d < x_c.n_d and x_c.n_d < steps", "steps <= n_d")
    assert chain.overlap is None and chain.gap is not None


def test_an_int_and_a_float_compare_as_numbers() -> None:
    assert _verdict("n_d < w", "n_d >= w").proven
    gap = _verdict("n_d < w", "n_d > w")
    assert _text(gap.gap) == "n_d = 0, w = 0"


def test_steps_and_time_take_only_the_values_a_run_gives() -> None:
    assert satisfiable(_prover(), _bind("steps < 0")) is False
    assert satisfiable(_prover(period_ms=10), _bind("t > 0 and t < 0.01")) is False
    assert satisfiable(_prover(period_ms=10), _bind("t > 0 and t <= 0.01")) is True
    assert satisfiable(_prover(period_ms=30), _bind("t == 0.1")) is False


def test_memory_that_nothing_writes_is_a_constant_of_any_type() -> None:
    v = _verdict("STATUS == FREE", "STATUS == FREE and ok", STATUS="FREE")
    assert isinstance(v.overlap, tuple) and _text(v.overlap[0]) == "ok = true"
    assert satisfiable(_prover(STATUS="FREE"), _bind("STATUS == BUSY")) is False
    assert satisfiable(_prover(w=21.0), _bind("x_r.w > w and x_r.w <= 21")) is False
    overlap = _verdict("x_r.w > w", "x_r.w <= 35.0", w=21.0).overlap
    assert isinstance(overlap, tuple) and _text(overlap[0]) == "x_r.w = 22"
    assert satisfiable(_prover(), _bind("w < 1 and w > 2")) is False
    assert satisfiable(_prover(), _bind("ok and not ok")) is False


def test_many_atoms_are_no_burden() -> None:
    scope = Scope(memory={f"b{i}": ValueType("bool") for i in range(40)}, inputs={})
    node = bind(parse_predicate(" or ".join(f"b{i}" for i in range(40))), scope)
    v = check_selection(Prover(Budget(30.0)), [node])
    assert v.overlap is None
    assert _text(v.gap) == ", ".join(f"b{i} = false" for i in range(40))


def test_a_question_too_hard_for_the_time_limit_is_unknown() -> None:
    names = [f"h{i}" for i in range(11)]
    scope = Scope(memory={n: ValueType("int") for n in names}, inputs={})
    pigeons = " and ".join(
        [f"0 <= {n} <= 9" for n in names]
        + [f"{a} != {b}" for i, a in enumerate(names) for b in names[i + 1 :]]
    )
    found = satisfiable(Prover(Budget(0.3)), bind(parse_predicate(pigeons), scope))
    assert isinstance(found, Unknown) and "time limit (0.3 s)" in found.reason


def test_the_time_limit_is_set_for_a_block_of_code() -> None:
    assert time_limit_s() == DEFAULT_TIMEOUT_S
    with time_limit(7.5):
        assert time_limit_s() == 7.5
    assert time_limit_s() == DEFAULT_TIMEOUT_S
