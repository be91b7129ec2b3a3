"""`{device_param: ...}`: the design reads what a device's parameters say (the robot, stated
once), and block ports sized by a parameter (`vector[robot.joints]`) take each use's length."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.spec.load import check_spec
from redcube.spec.types import pose_from_yaml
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
    assert len(uses) == 7  # hold, forward kinematics; bounded lag, IK, speed limits, motors; pose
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
            "init: {device_param: R1.pose}",
            "init: {device_param: R1.poze}",
            "device R1 has no parameter 'poze'",
        ),
        (
            "init: {device_param: E1.container.pose}",
            "init: {device_param: container.pose}",
            "but its buffers are connected to no device",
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


def test_c1_reads_the_camera_s_and_the_container_s_poses_from_the_devices() -> None:
    """Each pose is written once, in a device's parameters: the plant places the camera and
    the container from them, c1's memory and r1_1's measuring block read them."""
    system = check_spec(SPECS / "agent_a1.yaml").system
    assert system is not None
    c1 = system.subsystem("c1")
    camera = system.devices["R1"].params["pose"]
    container = system.devices["E1"].params["container"]["pose"]
    assert c1.memory["T_0_C"].init == pose_from_yaml(camera)
    assert c1.memory["T_0_P"].init == pose_from_yaml(container)
    assert c1.memory["T_0_C"].device_param == "R1's pose"
    assert c1.memory["T_0_P"].device_param == "E1's container.pose"
    assert c1.memory["T_EG_d"].device_param is None
    (measure,) = system.subsystem("r1_1").behaviours["Measure"].transitions[1].blocks
    assert measure.params["T_0_C"] == camera
    assert measure.device_params == {
        "width": "R1's width",
        "height": "R1's height",
        "fov_deg": "R1's fov_deg",
        "T_0_C": "R1's pose",
    }
    assert A1.count("[-0.25, 0.40, 0.55]") == 1 and A1.count("[0.35, -0.15, 0.0]") == 1


PRESSES = (Path(__file__).parent / "bad" / "devparam_template_device_split.yaml").read_text()


def test_an_instance_reads_the_devices_it_binds_for_the_template_s(tmp_path: Path) -> None:
    """The template names E1; the instance a2 binds E2 in its place, so its c reads E2's gain
    (an instance that binds nothing else reads E1's)."""
    text = PRESSES.replace("outputs: {y: {to: E3}}", "outputs: {y: {to: E2}}")
    text = text.replace("  E2: *press\n  E3: *press\n", "  E2:\n" + _press(1.5))
    assert "E3" not in text.split("devices:")[1]
    result = check_spec(_write(tmp_path, text))
    assert result.ok, [d.render() for d in result.errors]
    system = result.system
    assert system.subsystem("a1.c").memory["g"].init == 2.5
    assert system.subsystem("a2.c").memory["g"].init == 1.5
    assert system.subsystem("a2.c").memory["g"].device_param == "E2's gain"


def _press(gain: float) -> str:
    return (
        "    kind: real_effector\n    period_ms: 10\n"
        "    inputs:\n      force: {type: float, unit: N}\n"
        "    outputs:\n      pos: {type: float, unit: m}\n"
        f"    params: {{gain: {gain}}}\n"
    )


def test_a_parameter_named_like_a_device_is_refused_where_it_is_read(tmp_path: Path) -> None:
    text = PRESSES.replace("params: {gain: 2.5}", "params: {gain: 2.5, E2: {gain: 1.0}}")
    text = text.replace(
        "        e:\n          kind: virtual_effector\n          period_ms: 10\n",
        "        e:\n          kind: virtual_effector\n          period_ms: 10\n"
        "          memory:\n            h: {type: float, init: {device_param: E2.gain}}\n",
    )
    errors = _errors(_write(tmp_path, text))
    assert any("'E2' names both device E2 and a parameter of device E1" in e for e in errors), (
        errors
    )


def test_the_schema_gives_the_form() -> None:
    """`redcube schema`: a device parameter's size or initial value is `{device_param: TEXT}`,
    TEXT non-empty parts joined by dots (NAME.KEY..., or DEVICE.NAME...)."""
    jsonschema = pytest.importorskip("jsonschema")
    from redcube.spec.source import parse_yaml
    from redcube.spec.templates import source_schema

    validator = jsonschema.Draft202012Validator(source_schema())
    form = source_schema()["$defs"]["DeviceParam"]
    for text in ("robot.joints", "R1.pose", "E1.container.pose", "gain"):
        assert validator.evolve(schema=form).is_valid({"device_param": text}), text
    for bad in ("E1..pose", ".pose", "pose.", "", 3, ["R1", "pose"]):
        assert not validator.evolve(schema=form).is_valid({"device_param": bad}), bad
    assert not validator.evolve(schema=form).is_valid({"device_param": "R1.pose", "x": 1})
    assert list(validator.iter_errors(parse_yaml(A1).data)) == []
    sized = A1.replace("size: {device_param: robot.joints}", "size: {device_param: E1..joints}", 1)
    assert list(validator.iter_errors(parse_yaml(sized).data))
