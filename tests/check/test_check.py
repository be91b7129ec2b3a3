"""`redcube check`: a corpus of properties with their verdicts; every counterexample is
replayed by the interpreter on the scripted plant to the same violation."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.check.engine import check_property
from redcube.check.model import SystemModel
from redcube.check.props import Property, parse_contract, parse_property
from redcube.check.scenario import replay, write_scenario
from redcube.expr.parse import ExprError
from redcube.spec.load import load_spec
from redcube.spec.types import ValueType
from tests.conftest import ROOT

LIGHT = ROOT / "specs" / "examples" / "traffic_light.yaml"
BROKEN = ROOT / "specs" / "examples" / "traffic_light_broken.yaml"
A1 = ROOT / "specs" / "agent_a1.yaml"
PIGEONS = Path(__file__).parent / "pigeons.yaml"
PIGEONHOLE = (Path(__file__).parent / "pigeons.txt").read_text().strip()

CORPUS = [
    # spec, kind, condition, steps, timeout, verdict
    (LIGHT, "never", "L1.green and controller.phase == RED", 40, 60, "holds"),
    (LIGHT, "never", "L1.green and (L1.red or L1.amber)", 40, 60, "holds"),
    (LIGHT, "always", "L1.red or L1.amber or L1.green or t == 0", 40, 60, "holds"),
    (LIGHT, "never", "controller.elapsed > 10000", 40, 60, "holds"),
    (LIGHT, "never", "controller.phase == RED", 30, 60, "bounded"),
    (BROKEN, "never", "L1.green and controller.phase == RED", 60, 60, "violated"),
    (BROKEN, "never", "L1.green and controller.phase == AMBER", 60, 60, "violated"),
    (BROKEN, "never", "controller in Cycle and new(controller.x_b)", 60, 60, "violated"),
    (A1, "never", "STATUS == BUSY and c1 in Pick", 4, 60, "holds"),
    (A1, "never", "c1 in Place and STATUS == FREE", 4, 60, "holds"),
    # Since c1's Idle sends a command only on a new gripper pose, this one holds for every
    # run of the bounded depth but is no longer k-inductive (not for k up to 24, measured)
    (A1, "never", "e1_1 in Move and e1_1.steps > e1_1.x_c.n_d", 12, 120, "bounded"),
    (PIGEONS, "never", PIGEONHOLE, 4, 1, "unknown"),
]


def _prop(spec: Path, kind: str, text: str) -> tuple[SystemModel, Property]:
    system = load_spec(spec)
    return SystemModel(system), Property("p", kind, text, parse_property(text, system))


@pytest.mark.parametrize(
    ("spec", "kind", "text", "steps", "timeout", "expected"),
    CORPUS,
    ids=[f"{s.stem}: {k} {t[:60]}" for s, k, t, *_ in CORPUS],
)
def test_the_corpus_of_properties(
    spec: Path, kind: str, text: str, steps: int, timeout: float, expected: str, tmp_path: Path
) -> None:
    model, prop = _prop(spec, kind, text)
    verdict = check_property(model, prop, steps, timeout)
    assert verdict.status == expected, verdict.text
    cex = verdict.counterexample
    assert (cex is not None) == (expected == "violated")
    if cex is not None:
        path = tmp_path / "cex.yaml"
        write_scenario(cex, path, prop, str(spec))
        assert replay(model.system, path, prop) == cex.violation_tick


def test_the_broken_light_s_counterexample_is_the_shortest_and_replays_through_the_cli(
    tmp_path: Path,
) -> None:
    path = tmp_path / "cex.yaml"
    result = CliRunner().invoke(
        app_(), ["check", str(BROKEN), "--steps", "60", "--counterexample", str(path)]
    )
    assert result.exit_code == 1, result.output
    lines = result.output.splitlines()
    assert (
        "no_green_while_crossing: never L1.green and controller.phase == RED: "
        "violated after 49 steps" in lines
    )
    assert (
        "lamps_never_conflict: never L1.green and (L1.red or L1.amber): "
        "holds for every run (1-induction)" in lines
    )
    last = next(line for line in lines if line.strip().startswith("49 "))
    assert last.split() == ["49", "0.800", "Sense", "Cycle", "Hold", "true", "RED"]
    scenario = path.with_name("cex_no_green_while_crossing.yaml")
    assert "value: true" in scenario.read_text()
    run = CliRunner().invoke(app_(), ["run", str(BROKEN), "--scenario", str(scenario), "-q"])
    assert run.exit_code == 0, run.output
    model, prop = _prop(BROKEN, "never", "L1.green and controller.phase == RED")
    assert replay(model.system, scenario, prop) == 80  # t = 0.8 s, as the table says


def test_the_reference_agent_s_own_properties_hold() -> None:
    result = CliRunner().invoke(app_(), ["check", str(A1)])
    assert result.exit_code == 0, result.output
    assert result.output.count("holds for every run") == 2, result.output


def test_the_shipped_properties_hold() -> None:
    result = CliRunner().invoke(app_(), ["check", str(LIGHT)])
    assert result.exit_code == 0, result.output
    assert result.output.count("holds for every run") == 2


def app_():  # noqa: ANN202
    from redcube.cli.main import app

    return app


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("controler.phase == RED", "unknown name 'controler.phase'"),
        ("phase == BLUE", "'BLUE' is not a value"),
        ("controller in Walk", "controller has no behaviour 'Walk'"),
        ("L1.green == 1", "cannot compare bool with int"),
        ("controller.phase < RED", "'<' needs numbers"),
        ("lamps.y_L.red", "subsystem lamps has no input buffer 'y_L'"),
        ("__import__('os')", "is not allowed"),
        ("controller.elapsed + 1 > 2", "arithmetic is allowed only in a block's contract"),
        ("L1.green and", "syntax error in property"),
        ("B1.pressed", "device B1 has no input channel"),
    ],
)
def test_a_bad_property_is_refused_with_its_place(text: str, message: str) -> None:
    system = load_spec(LIGHT)
    with pytest.raises(ExprError) as info:
        parse_property(text, system)
    assert message in info.value.message


def test_a_bad_property_through_the_cli_is_located_and_exits_1() -> None:
    result = CliRunner().invoke(app_(), ["check", str(LIGHT), "--never", "L1.gren"])
    assert result.exit_code == 1
    assert "--never:1:1: error: device L1 has no channel 'gren'" in result.output
    assert "Traceback" not in result.output


def test_contracts_have_plus_and_minus_and_read_parameters() -> None:
    ports = {"value": ValueType("int"), "next": ValueType("int")}
    node = parse_contract("next == value + 1 or next == ceiling", ports, {"ceiling": 10})
    assert node is not None
    with pytest.raises(ExprError):
        parse_contract("next == value * 2", ports)
