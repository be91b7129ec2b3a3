"""`redcube check` on a system of several agents: properties name subsystems AGENT.SUB (the
key runs use), the model delivers inter-agent buffers by key, and counterexamples and their
replays speak of a1.c and a2.c."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.check.engine import check_property
from redcube.check.model import SystemModel
from redcube.check.props import Property, parse_property
from redcube.check.scenario import replay, write_scenario
from redcube.cli.main import app
from redcube.expr.parse import ExprError
from redcube.spec.load import load_spec
from tests.conftest import SPECS

RING = SPECS / "examples" / "token_ring.yaml"


@pytest.fixture(scope="module")
def ring():
    system = load_spec(RING)
    return system, SystemModel(system)


@pytest.mark.parametrize(
    ("kind", "text", "expected"),
    [
        ("never", "a1.c.has and a2.c.has", "holds"),  # one token: one holder at a time
        ("never", "a1.c in Hold and a2.c in Hold", "holds"),
        ("never", "new(a2.c.x_t) and a2.c.has", "holds"),  # the holder has nothing pending
        ("never", "a2.c in Hold", "violated"),
        ("never", "new(a1.c.x_t)", "violated"),
        ("always", "a1.c.has or not a2.c.has or a2.c.steps >= 0", "holds"),
    ],
)
def test_properties_across_agents(ring, kind, text, expected, tmp_path: Path) -> None:
    system, model = ring
    prop = Property("p", kind, text, parse_property(text, system))
    verdict = check_property(model, prop, 40, 60)
    assert verdict.status == expected, verdict.text
    if verdict.counterexample is not None:
        path = tmp_path / "cex.yaml"
        write_scenario(verdict.counterexample, path, prop, str(RING))
        assert replay(system, path, prop) == verdict.counterexample.violation_tick


def test_the_counterexample_table_names_each_agents_subsystem() -> None:
    result = CliRunner().invoke(app, ["check", str(RING), "--never", "a2.c in Hold"])
    assert result.exit_code == 1, result.output
    lines = result.output.splitlines()
    assert "--never #1: never a2.c in Hold: violated after 7 steps" in lines
    head = next(line for line in lines if line.strip().startswith("step"))
    # each subsystem's behaviour in the step, then the property's name (a2.c's active
    # behaviour after the step)
    assert head.split() == ["step", "t", "(s)", "a1.c", "a2.c", "a2.c"]
    # a1.c passes the token at 0.040 s, a2.c takes it at 0.060 s and holds it from 0.090 s.
    rows = [line.split() for line in lines[lines.index(head) + 2 :]]
    assert rows[3] == ["4", "0.040", "Hold", "·", "(none)"]
    assert rows[4] == ["5", "0.060", "Wait", "Take", "(none)"]
    assert rows[6] == ["7", "0.090", "·", "Hold", "Hold"]


@pytest.mark.parametrize(
    ("text", "message", "hint"),
    [
        ("c.has", "subsystem 'c' must be named with its agent", "write a1.c.has or a2.c.has"),
        ("has", "'has' is a memory field of a1.c, a2.c: say which", "e.g. a1.c.has"),
        ("a1.c", "'a1.c' is a subsystem: compare its behaviour with 'in'", None),
        ("c in Hold", "subsystem 'c' must be named with its agent", "a1.c in … or a2.c in …"),
        ("a3.c in Hold", "SUBSYSTEM in BEHAVIOUR", "did you mean 'a"),
        ("a1.c in Pass", "a1.c has no behaviour 'Pass'", None),
        ("new(a1.c.y_t)", "'a1.c.y_t' is not an input buffer", None),
        ("a1.c.x_t.count", "input buffer a1.c.x_t has no field 'count'", None),
        ("a1.c.x_t.token.more", "names are FIELD, SUBSYSTEM.FIELD", None),
        ("nothing", "unknown name 'nothing'", "AGENT.SUBSYSTEM: a1.c, a2.c"),
    ],
)
def test_a_bad_name_in_a_system_of_agents(ring, text: str, message: str, hint) -> None:
    with pytest.raises(ExprError) as info:
        parse_property(text, ring[0])
    assert message in info.value.message
    if hint is not None:
        assert hint in (info.value.hint or "")


def test_the_examples_own_properties_hold() -> None:
    result = CliRunner().invoke(app, ["check", str(RING)])
    assert result.exit_code == 0, result.output
    assert "one_holder: never a1.c.has and a2.c.has: holds for every run" in result.output
    assert result.output.count("holds for every run") == 2


def test_a_property_naming_a_subsystem_without_its_agent_is_located(tmp_path: Path) -> None:
    spec = tmp_path / "ring.yaml"
    spec.write_text(
        RING.read_text(encoding="utf-8").replace(
            "never: a1.c.has and a2.c.has", "never: a1.c.has and c.has"
        ),
        encoding="utf-8",
    )
    result = CliRunner().invoke(app, ["check", str(spec)])
    assert result.exit_code == 1
    assert "subsystem 'c' must be named with its agent" in result.output
    assert "write a1.c.has or a2.c.has" in result.output
    assert f"{spec}:" in result.output and "Traceback" not in result.output
