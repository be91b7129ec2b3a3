"""`redcube validate` on the seed's design prints the seed's figures and the FSM proofs."""

from __future__ import annotations

from pathlib import Path

import pytest
from spec_corpus import HERE
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.spec.load import check_spec

A1 = HERE / "a1" / "agent_a1.yaml"
REAL_A1 = HERE.parent.parent / "specs" / "agent_a1.yaml"

SEED_FIGURES = [
    "c1 step / e1_1 step = 10",
    "c1.n_d = 10 = c1 step / e1_1 step",
    "belt_speed_max = 0.1 m/s: 4 mm per r1_1 step (40 ms)",
    "tip_speed_max = 1 m/s: 1 mm per e1_1 step (1 ms)",
    "tip_speed_max = 1 m/s: 1 cm per c1 step (10 ms)",
]
PROOFS = [
    "c1: initial conditions of Idle, Pick, Place are mutually exclusive and exhaustive "
    "(proven for all values of new(x_r), STATUS)",
    "e1_1: initial conditions of Idle, Move are mutually exclusive and exhaustive "
    "(proven for all values of new(x_c))",
    "r1_1: initial conditions of Measure are mutually exclusive and exhaustive "
    "(proven: they read nothing)",
    "r1_1: Measure is its only behaviour and runs forever",
]


def _validate(path: Path) -> tuple[int, list[str]]:
    result = CliRunner().invoke(app, ["validate", str(path)])
    return result.exit_code, result.output.splitlines()


def test_validate_prints_the_seed_figures_and_proofs() -> None:
    code, lines = _validate(A1)
    assert code == 0, "\n".join(lines)
    assert lines[0] == f"{A1}: valid: 1 agent, 3 subsystems, 6 behaviours, 16 blocks"
    assert (
        lines[1]
        == "  time: base step 1 ms; c1 10 ms, e1_1 1 ms, r1_1 40 ms; devices E1 1 ms, R1 40 ms"
    )
    for fact in SEED_FIGURES + PROOFS:
        assert f"  {fact}" in lines


def test_the_facts_are_in_the_checked_system() -> None:
    result = check_spec(A1)
    assert result.ok and not result.warnings
    facts = [str(f) for f in result.system.facts]  # type: ignore[union-attr]
    assert set(SEED_FIGURES + PROOFS) <= set(facts)
    assert result.system.subsystem("c1").memory["n_d"].init == 10  # type: ignore[union-attr]


@pytest.mark.parametrize(
    ("speed", "travel"), [("0.05", "2 mm"), ("0.25", "1 cm"), ("0.3", "12 mm"), ("0.75", "3 cm")]
)
def test_belt_travel_follows_the_assumed_speed(tmp_path: Path, speed: str, travel: str) -> None:
    text = A1.read_text().replace("    value: 0.1\n", f"    value: {speed}\n", 1)
    (tmp_path / "a1_stubs.py").write_text((A1.parent / "a1_stubs.py").read_text())
    spec = tmp_path / "agent_a1.yaml"
    spec.write_text(text)
    code, lines = _validate(spec)
    assert code == 0
    assert f"  belt_speed_max = {speed} m/s: {travel} per r1_1 step (40 ms)" in lines


def test_a_control_step_that_is_not_a_whole_number_of_effector_steps(tmp_path: Path) -> None:
    text = A1.read_text().replace("        period_ms: 1\n", "        period_ms: 3\n", 1)
    (tmp_path / "a1_stubs.py").write_text((A1.parent / "a1_stubs.py").read_text())
    spec = tmp_path / "agent_a1.yaml"
    spec.write_text(text)
    code, lines = _validate(spec)
    assert code == 1
    assert any(
        "error: c1's step (10 ms) / e1_1's step (3 ms) is not a whole number" in x for x in lines
    )


def test_the_reference_spec_prints_the_same_figures() -> None:
    code, lines = _validate(REAL_A1)
    assert code == 0, "\n".join(lines)
    for fact in SEED_FIGURES:
        assert f"  {fact}" in lines
    assert any(
        x.startswith("  c1: initial conditions of Idle, Pick, Place are mutually exclusive")
        for x in lines
    )
