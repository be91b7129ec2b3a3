"""The value types' registry (`redcube.spec.types.REGISTRY`): every type keeps the same
promises — its literals read, conform, survive JSON and copies, its default conforms, its
non-finite values are refused, its comparisons are the ones it declares — and every place
that lists the types (the schema, the docs, the solver, block ports) lists the registry's.

A type added to the registry without an entry in EXAMPLES and NON_FINITE fails here."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from redcube.expr.bound import Scope, bind
from redcube.expr.parse import ExprError, parse_predicate
from redcube.expr.smt import SUPPORTED
from redcube.runtime.values import copy_value, to_json
from redcube.spec.types import (
    FIELD_KINDS,
    KINDS,
    ORDER,
    REGISTRY,
    ValueType,
    conforms,
    default,
    field_details_problem,
    kind_of,
    literal,
    owner,
    parse_block_type,
    text,
    write_check,
)

ROOT = Path(__file__).resolve().parents[2]

TYPES: dict[str, ValueType] = {
    "float": ValueType("float", unit="m"),
    "int": ValueType("int"),
    "bool": ValueType("bool"),
    "enum": ValueType("enum", values=("FREE", "BUSY")),
    "pose": ValueType("pose"),
    "vector": ValueType("vector", unit="rad", size=3),
    "image": ValueType("image", shape=(4, 6, 3)),
    "twist": ValueType("twist"),
}
"""A declared type of every field kind."""

EXAMPLES: dict[str, list[Any]] = {
    "float": [0.25, -3, 1e9],
    "int": [0, -7, 2**40],
    "bool": [True, False],
    "enum": ["FREE", "BUSY"],
    "pose": ["identity", {"xyz": [0.5, -0.1, 0.75], "rpy_deg": [180, 0, -90]},
             {"xyz": [0, 0, 1], "quat": [0, 0, 0.7071068, 0.7071068]}],
    "vector": [[0.0, -1.5708, 1.5708], [1, 2, 3]],
    "twist": [{"v": [0.1, 0.0, 0.0], "w": [0.0, 0.0, 0.5]}, {"w": [0, 0, -1]}, {}],
}
"""YAML literals of every type that has them."""

NON_FINITE: dict[str, list[Any]] = {
    "float": [math.nan, math.inf, np.float64(-np.inf)],
    "int": [],
    "bool": [],
    "enum": [],
    "pose": [pin.SE3(np.eye(3), np.array([0.0, math.nan, 0.0])),
             pin.SE3(np.full((3, 3), math.inf), np.zeros(3))],
    "vector": [np.array([0.0, math.inf, 0.0])],
    "image": [],
    "twist": [pin.Motion(np.array([math.nan, 0.0, 0.0]), np.zeros(3)),
              pin.Motion(np.zeros(3), np.array([0.0, 0.0, -math.inf]))],
}
"""Run-time values of the right representation that are not finite: refused by `conforms`."""

BAD_LITERALS: dict[str, list[Any]] = {
    "float": [math.nan, "1.0", True, None],
    "int": [1.5, True, "3"],
    "bool": [1, "true"],
    "enum": ["OTHER", 0],
    "pose": [[0, 0, 0], {"xyz": [0, 0]}, {"xyz": [0, 0, math.inf]}, {"pos": [0, 0, 0]}],
    "vector": [[0, 0], [0, "a", 0], [0, math.nan, 0], 3.0],
    "image": [[[0, 0, 0]]],
    "twist": [[0, 0, 0, 0, 0, 0], "zero", {"v": [0, 0]}, {"v": [0, 0, math.nan]},
              {"linear": [0, 0, 0]}, {"v": [0, True, 0]}],
}


def _samples(kind: str) -> list[tuple[ValueType, Any]]:
    return [(TYPES[kind], literal(TYPES[kind], data)) for data in EXAMPLES.get(kind, [])]


def test_every_field_kind_is_covered_here() -> None:
    assert set(TYPES) == set(FIELD_KINDS) == set(NON_FINITE) == set(BAD_LITERALS)
    assert set(EXAMPLES) == {k for k in FIELD_KINDS if REGISTRY[k].has_literal}
    assert KINDS == (*FIELD_KINDS, "any")


@pytest.mark.parametrize("kind", FIELD_KINDS)
def test_literals_conform_and_survive_json_and_copies(kind: str) -> None:
    for vtype, value in _samples(kind):
        assert conforms(vtype, value) is None, value
        assert owner(value) is kind_of(kind)
        data = to_json(value)
        assert json.loads(json.dumps(data, allow_nan=False)) == data
        back = kind_of(kind).from_json(vtype, data)
        assert conforms(vtype, back) is None
        assert to_json(back) == data
        copied = copy_value(value)
        assert to_json(copied) == data
        if not isinstance(value, (bool, int, float, str)):
            assert copied is not value  # a peer never aliases a mutable value


@pytest.mark.parametrize("kind", FIELD_KINDS)
def test_bad_literals_are_refused_with_a_reason(kind: str) -> None:
    for data in BAD_LITERALS[kind]:
        with pytest.raises(ValueError) as refused:
            literal(TYPES[kind], data)
        assert str(refused.value)


@pytest.mark.parametrize("kind", FIELD_KINDS)
def test_the_default_conforms(kind: str) -> None:
    value = default(TYPES[kind])
    assert value is not None
    assert conforms(TYPES[kind], value) is None
    assert text(TYPES[kind], value)


@pytest.mark.parametrize("kind", FIELD_KINDS)
def test_non_finite_values_are_refused_by_conforms_and_the_write_check(kind: str) -> None:
    refused: list[Any] = []

    def refuse(value: Any) -> Any:
        problem = conforms(TYPES[kind], value)
        if problem is None:
            return value
        refused.append(problem)
        raise ValueError(problem)

    check = write_check(TYPES[kind], refuse)
    for bad in NON_FINITE[kind]:
        assert conforms(TYPES[kind], bad) is not None
        with pytest.raises(ValueError):
            check(bad)
    for _, good in _samples(kind):
        assert check(good) is good
    assert len(refused) == len(NON_FINITE[kind])


@pytest.mark.parametrize("kind", FIELD_KINDS)
def test_conditions_compare_a_type_only_as_it_declares(kind: str) -> None:
    vtype = TYPES[kind]
    scope = Scope(memory={"a": vtype, "b": vtype}, inputs={})
    for op in ORDER:
        condition = parse_predicate(f"a {op} b")
        if op in kind_of(kind).comparisons:
            bind(condition, scope)
        else:
            with pytest.raises(ExprError):
                bind(condition, scope)


def test_the_solver_reads_the_types_the_registry_gives_a_sort() -> None:
    assert set(SUPPORTED) == {k for k, kind in REGISTRY.items() if kind.smt}
    assert {REGISTRY[k].smt for k in SUPPORTED} == {"bool", "int", "real", "enum"}
    for k in SUPPORTED:
        assert REGISTRY[k].comparisons, k  # a type the solver reads is one a condition compares


@pytest.mark.parametrize("kind", KINDS)
def test_block_ports_name_every_type(kind: str) -> None:
    assert parse_block_type(kind).kind == kind
    if REGISTRY[kind].sized:
        assert parse_block_type(f"{kind}[6]").size == 6


def test_details_are_checked_by_the_types_that_take_them() -> None:
    assert field_details_problem("vector", None, None, None, False, None) == (
        "a vector field needs 'size'"
    )
    assert field_details_problem("float", 3, None, None, False, None) == (
        "'size' is for vector fields only"
    )
    assert field_details_problem("enum", None, None, None, False, None) == (
        "an enum field needs 'values', e.g. [FREE, BUSY]"
    )
    assert field_details_problem("int", None, ["A"], None, False, None) == (
        "'values' is for enum fields only"
    )
    assert field_details_problem("pose", None, None, [4, 6, 3], False, None) == (
        "'shape' is for image fields only, as [height, width, 3]"
    )
    assert field_details_problem("image", None, None, None, True, None) == (
        "an image field has no initial value"
    )
    for kind in FIELD_KINDS:
        t = TYPES[kind]
        assert field_details_problem(
            kind, t.size, list(t.values) or None, list(t.shape) if t.shape else None, False,
            t.unit,
        ) is None


def test_the_schema_offers_the_registry_s_field_types() -> None:
    from redcube.spec.templates import source_schema

    schema = source_schema()
    field_type = schema["$defs"]["FieldModel"]["properties"]["type"]
    assert field_type["enum"] == list(FIELD_KINDS)


def test_the_spec_reference_documents_every_field_type() -> None:
    reference = (ROOT / "docs" / "spec-reference.md").read_text(encoding="utf-8")
    row = next(line for line in reference.splitlines() if line.startswith("| `type` |"))
    assert re.findall(r"`([a-z_]+)`", row.split("|")[2]) == list(FIELD_KINDS)
    init_rows = re.findall(r"^\| `([a-z_]+)` \|", reference, flags=re.MULTILINE)
    for kind in FIELD_KINDS:
        assert kind in init_rows, f"the initial values table has no row for {kind}"


# -- twist: linear and angular velocity ---------------------------------------------------


def test_a_twist_reads_its_parts_in_their_units_and_writes_them_back() -> None:
    xi = literal(TYPES["twist"], {"v": [0.1, 0, 0], "w": [0, 0, 0.5]})
    assert isinstance(xi, pin.Motion)
    assert xi.linear.tolist() == [0.1, 0.0, 0.0] and xi.angular.tolist() == [0.0, 0.0, 0.5]
    assert literal(TYPES["twist"], {}).vector.tolist() == [0.0] * 6  # a part left out is zero
    assert to_json(xi) == {"v": [0.1, 0.0, 0.0], "w": [0.0, 0.0, 0.5]}
    assert text(TYPES["twist"], xi) == "v [0.1, 0, 0] m/s, w [0, 0, 0.5] rad/s"
    assert kind_of("twist").latex(xi, "") == (
        "(v = (0.1, 0, 0)\\,\\mathrm{m/s},\\ \\omega = (0, 0, 0.5)\\,\\mathrm{rad/s})"
    )
    assert str(TYPES["twist"]) == "twist"
    assert kind_of("twist").unit_text(TYPES["twist"]) == "m/s, rad/s"
    problem = conforms(TYPES["twist"], pin.Motion(np.zeros(3), np.array([0, math.nan, 0])))
    assert problem == "expected a finite twist, its angular part has nan at [1]"
    assert conforms(TYPES["twist"], np.zeros(6)) == "expected pinocchio.Motion, got ndarray"


def test_a_twist_is_compared_by_no_operator_and_fixes_its_units() -> None:
    scope = Scope(memory={"a": TYPES["twist"], "b": TYPES["twist"]}, inputs={})
    with pytest.raises(ExprError, match="cannot compare twist with twist"):
        bind(parse_predicate("a == b"), scope)
    assert kind_of("twist").comparisons == kind_of("pose").comparisons == ()
    assert field_details_problem("twist", None, None, None, True, "m/s") == (
        "a twist's units are fixed (v in m/s, w in rad/s): give it no 'unit'"
    )
    assert field_details_problem("twist", 6, None, None, False, None) == (
        "'size' is for vector fields only"
    )


TWIST_SPEC = """\
redcube: 1
name: twist_relay
description: A controller sends a twist to a virtual effector, which halves and keeps it.
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 20
        memory:
          xi_d:
            type: twist
            symbol: '\\xi_d'
            meaning: the commanded twist of the end effector
            init: {v: [0.1, 0.0, 0.0], w: [0.0, 0.0, 0.5]}
        outputs:
          y_e:
            to: e.x_c
            fields:
              xi: {type: twist, meaning: commanded twist}
        behaviours:
          Send:
            initial: true
            terminal: false
            transitions:
              - target: y_e
                set: {xi: xi_d}
      e:
        kind: virtual_effector
        period_ms: 10
        memory:
          xi: {type: twist, meaning: half the last commanded twist}
        inputs:
          x_c: {from: c.y_e}
        behaviours:
          Wait:
            initial: not new(x_c)
            terminal: true
          Take:
            initial: new(x_c)
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: twist_blocks:halve
                    in: {xi: x_c.xi}
                set: {xi: half}
"""

TWIST_BLOCKS = """\
import pinocchio as pin

from redcube.blocks import transition_block


@transition_block(reads={"xi": "twist"}, writes={"half": "twist"}, latex=r"\\xi / 2")
def halve(xi):
    \"\"\"Half a twist, both parts.\"\"\"
    return {"half": pin.Motion(xi.linear * 0.5, xi.angular * 0.5)}
"""


def test_a_spec_with_a_twist_in_a_buffer_validates_documents_draws_and_runs(
    tmp_path: Path,
) -> None:
    from typer.testing import CliRunner

    from redcube.cli.main import app

    spec = tmp_path / "twist_relay.yaml"
    spec.write_text(TWIST_SPEC, encoding="utf-8")
    (tmp_path / "twist_blocks.py").write_text(TWIST_BLOCKS, encoding="utf-8")
    cli = CliRunner()

    checked = cli.invoke(app, ["validate", str(spec)])
    assert checked.exit_code == 0, checked.output

    docs = tmp_path / "twist_relay.md"
    written = cli.invoke(app, ["docs", str(spec), "--output", str(docs)])
    assert written.exit_code == 0, written.output
    description = docs.read_text(encoding="utf-8")
    assert "| twist | m/s, rad/s | v \\[0.1, 0, 0\\] m/s, w \\[0, 0, 0.5\\] rad/s |" in description
    assert "| `xi` | `xi` | commanded twist | twist | m/s, rad/s |" in description
    latex = tmp_path / "twist_relay.tex"
    written = cli.invoke(app, ["docs", str(spec), "--format", "latex", "--output", str(latex)])
    assert written.exit_code == 0, written.output
    assert "m/s, rad/s" in latex.read_text(encoding="utf-8")

    drawn = cli.invoke(app, ["diagram", str(spec), "--format", "dot", "--out", str(tmp_path)])
    assert drawn.exit_code == 0, drawn.output
    assert any("xi" in f.read_text() for f in tmp_path.glob("*.dot"))

    trace, report = tmp_path / "run.jsonl", tmp_path / "run.json"
    ran = cli.invoke(app, ["run", str(spec), "--duration", "0.1", "--trace", str(trace),
                           "--report", str(report)])
    assert ran.exit_code == 0, ran.output
    assert json.loads(report.read_text())["outcome"] == "duration"
    steps = [json.loads(line) for line in trace.read_text().splitlines()]
    kept = [r["memory"]["xi"] for r in steps if r.get("type") == "step" and r.get("sub") == "e"
            and "xi" in (r.get("memory") or {})]
    assert {"v": [0.05, 0.0, 0.0], "w": [0.0, 0.0, 0.25]} in kept

    plot = tmp_path / "xi.png"
    plotted = cli.invoke(app, ["trace", "plot", str(trace), "--field", "e.memory.xi",
                               "--field", "e.memory.xi.wz", "--out", str(plot)])
    assert plotted.exit_code == 0, plotted.output
    assert plot.stat().st_size > 0
