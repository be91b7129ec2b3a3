"""`{device_param: ...}`: the design reads what a device's parameters say (the robot, stated
once), and block ports sized by a parameter (`vector[robot.joints]`) take each use's length."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.spec.load import check_spec
from tests.conftest import SPECS

A1 = (SPECS / "agent_a1.yaml").read_text()


def _write(tmp_path: Path, text: str, name: str = "spec.yaml") -> Path:
    (tmp_path / "scenarios").mkdir(exist_ok=True)
    for f in (SPECS / "scenarios").glob("*.yaml"):
        (tmp_path / "scenarios" / f.name).write_text(f.read_text())
    path = tmp_path / name
    path.write_text(text)
    return path


def _errors(path: Path) -> list[str]:
    return [d.render() for d in check_spec(path).errors]


def test_the_reference_reads_its_arm_from_the_effector() -> None:
    result = check_spec(SPECS / "agent_a1.yaml")
    assert result.ok, [d.render() for d in result.errors]
    system = result.system
    robot = system.devices["E1"].params["robot"]
    nq = len(robot["joints"])
    assert system.devices["E1"].inputs["m_dp"].vtype.size == nq
    assert system.devices["E1"].outputs["m_c"].vtype.size == nq
    e1 = system.subsystem("e1_1")
    assert e1.memory["theta_p"].vtype.size == nq
    assert list(e1.memory["theta_p"].init) == robot["home"]
    uses = [
        use
        for behaviour in e1.behaviours.values()
        for transition in behaviour.transitions
        for use in transition.blocks
    ]
    assert len(uses) == 6
    for use in uses:
        assert use.params["robot"] == robot, use.id
        for vtype in [*use.decl.reads.values(), *use.decl.writes.values()]:
            if vtype.kind == "vector":
                assert vtype.size == nq, use.id


def test_a_longer_arm_is_refused_at_its_description(tmp_path: Path) -> None:
    text = A1.replace("wrist_2_joint, wrist_3_joint]", "wrist_2_joint, wrist_3_joint, extra_joint]")
    assert text != A1
    errors = _errors(_write(tmp_path, text))
    # the URDF has no such joint, and gear ratios and home have six numbers: reported at the
    # robot description, not at the places that read it
    assert any("extra_joint" in e or "one per joint" in e for e in errors), errors


def test_a_memory_vector_of_the_wrong_size_meets_a_sized_port(tmp_path: Path) -> None:
    theta_p = "            unit: rad\n            symbol: \\Theta_p"
    text = A1.replace(
        "            size: {device_param: robot.joints}\n" + theta_p,
        "            size: 7\n" + theta_p,
    ).replace("init: {device_param: robot.home}", "init: [0, 0, 0, 0, 0, 0, 0]")
    assert text.count("size: 7") == 1
    errors = _errors(_write(tmp_path, text))
    assert any("vector[6]" in e and "theta_p" in e and "vector[7]" in e for e in errors), errors


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "init: {device_param: robot.home}",
            "init: {device_param: robot.hom}",
            "device E1 has no parameter 'robot.hom'",
        ),
        (
            "            init: 0.01\n",
            "            init: {device_param: robot.gear_ratios}\n",
            "but its buffers are connected to no device",
        ),
        (
            "  scenario: scenarios/default.yaml\n",
            "  scenario: scenarios/default.yaml\n  params: {belt: {length: {device_param: x}}}\n",
            "device_param is read only in a device's inputs and outputs and in a subsystem",
        ),
        (
            "                    params: {robot: {device_param: robot}, max_lag_rad: 0.15}",
            "                    params: {robot: {device_param: robot.tcp}, max_lag_rad: 0.15}",
            "port 'theta_p' is a vector[robot.joints], but its parameters have no 'robot.joints'",
        ),
    ],
)
def test_mistakes_are_located(tmp_path: Path, old: str, new: str, expected: str) -> None:
    assert A1.count(old) == 1, old
    path = _write(tmp_path, A1.replace(old, new))
    errors = _errors(path)
    found = [e for e in errors if expected in e]
    assert found, errors
    line = int(found[0].split(":")[1])
    assert "device_param" in path.read_text().splitlines()[line - 1], found[0]
