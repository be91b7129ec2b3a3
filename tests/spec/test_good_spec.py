"""A minimal spec that uses every part of the format validates cleanly and builds what it says."""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin
import pytest
from spec_corpus import GOOD
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.spec.load import check_spec, load_spec

MINIMAL = GOOD / "minimal.yaml"


def test_minimal_spec_validates_with_exit_0() -> None:
    result = CliRunner().invoke(app, ["validate", str(MINIMAL)])
    assert result.exit_code == 0, result.output
    assert f"{MINIMAL}: valid: 1 agent, 3 subsystems, 5 behaviours, 3 blocks" in result.output
    assert "warning" not in result.output and "error" not in result.output


def test_minimal_spec_quiet_prints_only_the_verdict() -> None:
    result = CliRunner().invoke(app, ["validate", "-q", str(MINIMAL)])
    assert result.exit_code == 0
    assert result.output.strip().splitlines() == [
        f"{MINIMAL}: valid: 1 agent, 3 subsystems, 5 behaviours, 3 blocks"
    ]


def test_minimal_spec_builds_the_declared_system() -> None:
    system = load_spec(MINIMAL)
    assert system.base_step_ms == 1
    c = system.subsystem("c")
    assert c.kind == "control" and c.period_ms == 2
    assert c.memory["n"].init == 2 and c.memory["n"].derived == "c step / e step"
    assert c.memory["mode"].init == "FREE"
    home = c.memory["home"].init
    assert isinstance(home, pin.SE3)
    assert home.translation.tolist() == pytest.approx([0.1, 0.0, 0.2])
    # Input buffers inherit the fields their peer declares.
    assert set(c.inputs["seen"].fields) == {"x"} and c.inputs["seen"].peer == "r"
    assert set(system.subsystem("e").inputs["cmd"].fields) == {"u", "n"}
    # A buffer to a device takes the device's fields.
    drive = system.subsystem("e").outputs["drive"]
    assert drive.peer_is_device and set(drive.fields) == {"u"}
    reach = c.behaviours["Reach"]
    assert [b.id for t in reach.transitions for b in t.blocks] == ["step_towards", "arrived"]
    assert reach.transitions[0].blocks[0].params == {"gain": 0.5}
    assert reach.reads_buffers() == {"seen", "pos"}


def test_minimal_spec_facts() -> None:
    facts = [str(f) for f in check_spec(MINIMAL).system.facts]  # type: ignore[union-attr]
    assert "c.n = 2 = c step / e step" in facts
    assert "speed_max = 0.5 m/s: 0.5 mm per e step (1 ms)" in facts
    assert "speed_max = 0.5 m/s: 1 mm per c step (2 ms)" in facts
    assert any(
        f.startswith("c: initial conditions of Idle, Reach, Back are mutually exclusive")
        for f in facts
    )
    assert "e: Follow is its only behaviour and runs forever" in facts


def test_bound_blocks_run(tmp_path: Path) -> None:
    block = load_spec(MINIMAL).subsystem("c").behaviours["Reach"].transitions[0].blocks[0]
    assert block.fn is not None
    assert block.fn(x=0.0, target=1.0, gain=0.5) == {"u": 0.5}


YAML_12 = """redcube: 1
name: switches
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          on: {type: bool, init: false}
          light: {type: enum, values: [ON, OFF], init: OFF}
        behaviours:
          Run: {initial: true, terminal: on and light == ON}
"""


def test_yes_no_on_off_are_names_not_booleans(tmp_path: Path) -> None:
    path = tmp_path / "switches.yaml"
    path.write_text(YAML_12)
    result = check_spec(path)
    assert result.ok, [d.render() for d in result.diagnostics]
    c = result.system.subsystem("c")  # type: ignore[union-attr]
    assert set(c.memory) == {"on", "light"}
    assert c.memory["light"].vtype.values == ("ON", "OFF") and c.memory["light"].init == "OFF"


def test_counts_are_singular_for_one() -> None:
    from spec_corpus import WARN

    path = WARN / "unreachable.yaml"
    result = CliRunner().invoke(app, ["validate", "-q", str(path)])
    assert result.exit_code == 0
    assert (
        f"{path}: valid: 1 agent, 1 subsystem, 3 behaviours, 0 blocks, 1 warning" in result.output
    )
