"""The arm description: well formed, primitives only, complete inertials, real-arm limits."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET

import pinocchio as pin
import pybullet as p
import pytest

from redcube.plant.config import ARM_URDF, FINGER_JOINT_NAMES, JOINT_NAMES, MAX_OPENING_M

ROOT = ET.parse(ARM_URDF).getroot()


def test_every_link_has_an_inertial_with_positive_mass() -> None:
    for link in ROOT.iter("link"):
        inertial = link.find("inertial")
        assert inertial is not None, link.get("name")
        assert float(inertial.find("mass").get("value")) > 0, link.get("name")
        inertia = inertial.find("inertia")
        assert all(float(inertia.get(k)) > 0 for k in ("ixx", "iyy", "izz")), link.get("name")


def test_geometry_is_primitive_and_paths_are_local() -> None:
    text = ARM_URDF.read_text()
    assert "package://" not in text and "<mesh" not in text
    for geometry in ROOT.iter("geometry"):
        kinds = {child.tag for child in geometry}
        assert kinds <= {"box", "cylinder", "sphere"}, kinds


def test_six_revolute_joints_with_ur5_limits_and_two_fingers() -> None:
    joints = {j.get("name"): j for j in ROOT.iter("joint")}
    for name in JOINT_NAMES:
        joint = joints[name]
        assert joint.get("type") == "revolute"
        limit = joint.find("limit")
        assert float(limit.get("velocity")) == pytest.approx(3.141592654)
        assert float(limit.get("upper")) > 3.0
    for name in FINGER_JOINT_NAMES:
        joint = joints[name]
        assert joint.get("type") == "prismatic"
        assert 2 * float(joint.find("limit").get("upper")) == pytest.approx(MAX_OPENING_M)
    tcp = [j for j in joints.values() if j.find("child").get("link") == "tcp"]
    assert len(tcp) == 1 and tcp[0].get("type") == "fixed"


def test_loads_in_pybullet_and_pinocchio() -> None:
    model = pin.buildModelFromUrdf(str(ARM_URDF))
    assert model.nq == 8 and model.existFrame("tcp")
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(ARM_URDF), useFixedBase=True, physicsClientId=client)
        names = {
            p.getJointInfo(body, j, physicsClientId=client)[1].decode()
            for j in range(p.getNumJoints(body, physicsClientId=client))
        }
        assert set(JOINT_NAMES) | set(FINGER_JOINT_NAMES) <= names
    finally:
        p.disconnect(client)


@pytest.mark.skipif(shutil.which("check_urdf") is None, reason="check_urdf not installed")
def test_check_urdf_accepts_it() -> None:
    result = subprocess.run(
        ["check_urdf", str(ARM_URDF)], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Successfully Parsed XML" in result.stdout
