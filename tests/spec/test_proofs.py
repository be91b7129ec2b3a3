"""The selection proofs by the SMT solver, through `check_spec` and `redcube validate`."""

from __future__ import annotations

import re
import time
from pathlib import Path
from types import SimpleNamespace

from spec_corpus import BAD, WARN
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.expr.bound import compile_predicate
from redcube.spec.load import check_spec
from tests.conftest import ROOT


def _validate(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["validate", *args])
    assert "Traceback" not in result.output
    return result.exit_code, result.output


def test_sixteen_atoms_answer_in_a_moment() -> None:
    """The enumeration took hours; the bound is ten times the 2 s target (loaded machines)."""
    start = time.perf_counter()
    result = check_spec(BAD / "sixteen_atoms.yaml")
    assert time.perf_counter() - start < 20.0
    assert [d.severity for d in result.diagnostics] == ["warning", "error"]


def test_the_reference_spec_is_proven_quickly() -> None:
    start = time.perf_counter()
    code, output = _validate("-q", str(ROOT / "specs" / "agent_a1.yaml"))
    assert time.perf_counter() - start < 20.0
    assert code == 0, output


def test_the_overlap_through_a_memory_threshold_happens_in_the_situation_printed() -> None:
    path = BAD / "memory_threshold_overlap.yaml"
    result = check_spec(path)
    (error,) = result.errors
    match = re.search(r"both hold when new\(x_s\) = true, x_s\.temp = (\S+) ", error.message)
    assert match, error.message
    sub = result.system.subsystem("c")  # type: ignore[union-attr]
    ctx = SimpleNamespace(
        memory={"high": sub.memory["high"].init},
        inputs={"x_s": {"temp": float(match.group(1))}},
        fresh={"x_s": True},
        steps=0,
        t=0.0,
        locals={},
    )
    holding = [name for name, b in sub.behaviours.items() if compile_predicate(b.initial)(ctx)]
    assert holding == ["Warm", "Mild"]


def test_a_question_the_solver_cannot_decide_in_time_is_a_warning(tmp_path: Path) -> None:
    start = time.perf_counter()
    code, output = _validate("--proof-timeout", "0.2", str(WARN / "not_provable.yaml"))
    assert time.perf_counter() - start < 10.0
    assert code == 0
    assert (
        "warning: not provable: whether behaviour Crowded of c is reachable: the time limit "
        "(0.2 s) ran out" in output
    )
    assert "--proof-timeout SECONDS" in output


def _spec(tmp_path: Path, behaviours: str, memory: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(
        "redcube: 1\nname: s\nagents:\n  a:\n    subsystems:\n      c:\n        kind: control\n"
        f"        period_ms: 10\n        memory:\n{memory}        behaviours:\n{behaviours}"
    )
    return path


def test_a_behaviour_that_writes_what_its_end_tests_only_as_false_never_ends(
    tmp_path: Path,
) -> None:
    memory = "          done: {type: bool}\n          go: {type: bool}\n"
    never = (
        "          Work: {initial: go, terminal: done,"
        " transitions: [{target: memory, set: {done: {value: false}}}]}\n"
        "          Rest: {initial: not go, terminal: true,"
        " transitions: [{target: memory, set: {go: {value: true}}}]}\n"
    )
    result = check_spec(_spec(tmp_path, never, memory))
    (warning,) = result.warnings
    assert "behaviour Work of c can never end: selected when go = true" in warning.message
    assert "no value its steps give done makes it true" in warning.message
    fine = never.replace("done: {value: false}", "done: {value: true}")
    assert check_spec(_spec(tmp_path, fine, memory)).diagnostics == []


def test_a_behaviour_that_ends_under_a_when_can_end(tmp_path: Path) -> None:
    memory = "          n: {type: int}\n          go: {type: bool}\n"
    behaviours = (
        "          Work: {initial: go, terminal: n >= 3,"
        " transitions: [{target: memory, when: steps > 5, set: {n: {value: 3}}}]}\n"
        "          Rest: {initial: not go, terminal: true,"
        " transitions: [{target: memory, set: {go: {value: true}}}]}\n"
    )
    assert check_spec(_spec(tmp_path, behaviours, memory)).diagnostics == []
