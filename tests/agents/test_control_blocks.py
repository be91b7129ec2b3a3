"""The control subsystem's SE(3) blocks against cases worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.agents.a1 import control
from redcube.blocks import declaration
from redcube.spec.types import conforms

FLIP = np.diag([1.0, -1.0, -1.0])  # half a turn about x: a camera or gripper looking down
RZ90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _close(a: pin.SE3, b: pin.SE3) -> bool:
    return bool(np.allclose(a.homogeneous, b.homogeneous, atol=1e-12))


# The camera 0.75 m up, looking down; the cube 0.6 m in front of it, turned 90° about the
# optical axis; the gripper 0.3 m up, also looking down.
X_0C = pin.SE3(FLIP, np.array([0.5, 0.0, 0.75]))
X_CG = pin.SE3(RZ90, np.array([0.1, 0.05, 0.6]))
X_0E = pin.SE3(FLIP, np.array([0.4, 0.1, 0.3]))
# By hand: ^0T_G = (FLIP·RZ90, (0.6, -0.05, 0.15)); ^E_GT = ^0T_E^-1 ^0T_G =
# (FLIP·FLIP·RZ90, FLIP·((0.6, -0.05, 0.15) - (0.4, 0.1, 0.3))) = (RZ90, (0.2, 0.15, 0.15)).
X_EG = pin.SE3(RZ90, np.array([0.2, 0.15, 0.15]))


def test_object_in_gripper() -> None:
    got = control.object_in_gripper(X_0E=X_0E, X_0C=X_0C, X_CG=X_CG)
    assert set(got) == {"X_EG"}
    assert _close(got["X_EG"], X_EG)


def test_object_in_gripper_is_identity_when_the_gripper_holds_the_cube() -> None:
    X_0G = X_0C * X_CG
    assert _close(
        control.object_in_gripper(X_0E=X_0G, X_0C=X_0C, X_CG=X_CG)["X_EG"], pin.SE3.Identity()
    )


def test_container_in_gripper() -> None:
    X_0P = pin.SE3(np.eye(3), np.array([0.0, -0.55, 0.25]))
    # FLIP·((0, -0.55, 0.25) - (0.4, 0.1, 0.3)) = (-0.4, 0.65, 0.05); rotation FLIP·I = FLIP.
    got = control.container_in_gripper(X_0E=X_0E, X_0P=X_0P)["X_EP"]
    assert _close(got, pin.SE3(FLIP, np.array([-0.4, 0.65, 0.05])))


GRASP = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.1]))  # the cube 10 cm along the gripper's axis


def test_pose_error() -> None:
    error = control.pose_error(X_current=X_EG, X_desired=GRASP)["error"]
    # X_EG · GRASP^-1 = (RZ90, (0.2, 0.15, 0.15) + RZ90·(0, 0, -0.1)) = (RZ90, (0.2, 0.15, 0.05)).
    assert _close(error, pin.SE3(RZ90, np.array([0.2, 0.15, 0.05])))
    # Moving the gripper by the error puts the cube where it is wanted.
    assert _close(error.inverse() * X_EG, GRASP)


def test_pose_error_is_identity_at_the_goal() -> None:
    assert _close(control.pose_error(X_current=GRASP, X_desired=GRASP)["error"], pin.SE3.Identity())


LIMITS = {"max_step_m": 0.01, "max_step_rad": 0.03, "tolerance_m": 0.001, "tolerance_rad": 0.0175}


def _regulate(error: pin.SE3, **kw: float) -> dict:
    return control.regulator(error=error, **{**LIMITS, **kw})


def test_regulator_saturates_at_one_centimetre() -> None:
    p = np.array([0.2, 0.15, 0.05])
    got = _regulate(pin.SE3(np.eye(3), p))
    motion = got["motion"]
    assert np.linalg.norm(motion.translation) == pytest.approx(0.01, abs=1e-15)
    assert np.allclose(motion.translation, p / np.linalg.norm(p) * 0.01, atol=1e-15)
    assert np.array_equal(motion.rotation, np.eye(3))
    assert not control.is_zero_motion(motion) and got.get("arrived", False) is False


def test_regulator_saturates_at_its_angular_limit() -> None:
    motion = _regulate(pin.SE3(_rz(0.5), np.zeros(3)))["motion"]
    assert np.allclose(motion.rotation, _rz(0.03), atol=1e-12)
    assert np.array_equal(motion.translation, np.zeros(3))


def test_regulator_limits_translation_and_rotation_separately() -> None:
    motion = _regulate(pin.SE3(_rz(-1.0), np.array([0.0, -0.3, 0.0])))["motion"]
    assert np.allclose(motion.translation, [0.0, -0.01, 0.0], atol=1e-15)
    assert np.allclose(motion.rotation, _rz(-0.03), atol=1e-12)


def test_regulator_passes_a_small_error_whole() -> None:
    error = pin.SE3(_rz(0.02), np.array([0.004, -0.003, 0.0]))  # 5 mm, 0.02 rad: under the limits
    motion = _regulate(error)["motion"]
    assert _close(motion, error)


@pytest.mark.parametrize(
    "error",
    [
        pin.SE3(np.eye(3), np.array([0.0005, 0.0, 0.0])),
        pin.SE3(_rz(0.01), np.array([0.0, 0.0007, -0.0007])),
        pin.SE3(_rz(-0.0175), np.array([0.001, 0.0, 0.0])),  # on both tolerances
        pin.SE3.Identity(),
    ],
)
def test_regulator_returns_exactly_identity_within_the_tolerance(error: pin.SE3) -> None:
    got = _regulate(error)
    assert control.is_zero_motion(got["motion"])
    assert np.array_equal(got["motion"].homogeneous, np.eye(4))
    if "arrived" in got:
        assert got["arrived"] is True


@pytest.mark.parametrize(
    "error",
    [
        pin.SE3(np.eye(3), np.array([0.0011, 0.0, 0.0])),  # just beyond 1 mm
        pin.SE3(_rz(0.018), np.zeros(3)),  # just beyond 0.0175 rad
        pin.SE3(_rz(0.02), np.array([0.0005, 0.0, 0.0])),  # close in translation, not in angle
    ],
)
def test_regulator_moves_just_outside_the_tolerance(error: pin.SE3) -> None:
    got = _regulate(error)
    assert not control.is_zero_motion(got["motion"])
    assert _close(got["motion"], error)  # and, being small, by the whole error


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=6, max_size=6))
def test_regulator_never_exceeds_its_limits(v: list[float]) -> None:
    error = pin.exp6(pin.Motion(np.array(v)))
    motion = _regulate(error)["motion"]
    assert np.linalg.norm(motion.translation) <= 0.01 + 1e-12
    assert np.linalg.norm(pin.log3(motion.rotation)) <= 0.03 + 1e-9


IDENTITY = pin.SE3.Identity()
MOVING = pin.SE3(np.eye(3), np.array([0.01, 0.0, 0.0]))
ALMOST = pin.SE3(np.eye(3), np.array([1e-12, 0.0, 0.0]))


def test_is_zero_motion_is_exact() -> None:
    assert control.is_zero_motion(IDENTITY)
    assert not control.is_zero_motion(ALMOST) and not control.is_zero_motion(MOVING)


def test_grip_on_arrival_closes_on_the_cube_less_the_margin() -> None:
    assert control.grip_on_arrival(motion=IDENTITY, w=0.05, k=0.004, w_max=0.08) == {
        "w_e": pytest.approx(0.046)
    }
    assert control.grip_on_arrival(motion=MOVING, w=0.05, k=0.004, w_max=0.08) == {"w_e": 0.08}
    assert control.grip_on_arrival(motion=ALMOST, w=0.05, k=0.004, w_max=0.08) == {"w_e": 0.08}


def test_release_on_arrival_opens_over_the_container() -> None:
    assert control.release_on_arrival(motion=IDENTITY, w_p=0.046, w_max=0.08) == {"w_e": 0.08}
    assert control.release_on_arrival(motion=MOVING, w_p=0.046, w_max=0.08) == {"w_e": 0.046}


def test_status_blocks_on_both_branches() -> None:
    assert control.busy_on_arrival(motion=IDENTITY) == {"STATUS": "BUSY"}
    assert control.busy_on_arrival(motion=MOVING) == {"STATUS": "FREE"}
    assert control.free_on_arrival(motion=IDENTITY) == {"STATUS": "FREE"}
    assert control.free_on_arrival(motion=MOVING) == {"STATUS": "BUSY"}


SAMPLES = {"pose": (IDENTITY, MOVING, X_0E), "float": (0.05, 0.0, 0.08)}


@pytest.mark.parametrize(
    "block",
    [
        control.object_in_gripper,
        control.container_in_gripper,
        control.pose_error,
        control.regulator,
        control.grip_on_arrival,
        control.release_on_arrival,
        control.busy_on_arrival,
        control.free_on_arrival,
    ],
    ids=lambda b: b.__name__,
)
def test_outputs_have_the_declared_types(block) -> None:
    """Every result of every seed block, on each branch, is what its declaration writes."""
    decl = declaration(block)
    assert decl is not None and decl.latex, block.__name__
    for i in range(3):  # identity (arrived), a motion, an ordinary pose
        kwargs = {port: SAMPLES[vtype.kind][i] for port, vtype in decl.reads.items()}
        result = block(**kwargs)
        assert set(result) == set(decl.writes), (block.__name__, kwargs)
        for port, vtype in decl.writes.items():
            assert conforms(vtype, result[port]) is None, (block.__name__, port, result[port])
            if vtype.kind == "float":  # conforms takes an int too; these return floats
                assert isinstance(result[port], float), (block.__name__, port)
            if vtype.kind == "enum":
                assert result[port] in ("FREE", "BUSY")
