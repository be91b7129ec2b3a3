"""A 7-joint arm (the Panda) in the reference design: its spare joint is kept near home without
moving the TCP, and long moves go round its base the way its base joint can turn."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from redcube.agents.a1 import effector, tracking
from redcube.agents.a1.kinematics import arm_model
from redcube.spec.load import load_spec
from tests.conftest import SPECS

REFERENCE = load_spec(SPECS / "agent_a1.yaml").devices["E1"].params["robot"]
PANDA = load_spec(SPECS / "agent_a1_panda.yaml").devices["E1"].params["robot"]


def _step(robot, theta, motion, posture_rate):
    return effector.inverse_kinematics_step(motion, 10, theta, robot, posture_rate=posture_rate)[
        "theta_d"
    ]


def test_the_posture_turns_a_seven_joint_arm_home_without_moving_its_tcp() -> None:
    home = np.array(PANDA["home"], dtype=float)
    theta = home + np.array([0.3, -0.2, 0.4, 0.1, -0.3, 0.2, 0.5])  # wandered off home
    arm = arm_model(PANDA)
    motion = pin.SE3(np.eye(3), np.array([0.002, -0.001, 0.003]))
    plain, drawn = _step(PANDA, theta, motion, 0.0), _step(PANDA, theta, motion, 0.0005)
    # the same TCP pose (to the order of the step's square), other joints
    tcp = arm.fk(plain).translation, arm.fk(drawn).translation
    assert np.linalg.norm(tcp[0] - tcp[1]) < 2e-6
    assert np.linalg.norm(drawn - plain) > 1e-4
    assert np.linalg.norm(drawn - home) < np.linalg.norm(plain - home)  # nearer home


def test_a_six_joint_arm_has_no_spare_joint_and_the_step_is_the_same() -> None:
    theta = np.array(REFERENCE["home"], dtype=float) + 0.1
    motion = pin.SE3(pin.exp3(np.array([0.0, 0.0, 0.01])), np.array([0.003, 0.0, -0.002]))
    with_posture = _step(REFERENCE, theta, motion, 0.0005)
    assert np.array_equal(with_posture, _step(REFERENCE, theta, motion, 0.0))


def test_the_reference_arm_turns_the_shorter_way_round_whatever_the_turn() -> None:
    azimuths = tracking._base_azimuths(REFERENCE)
    assert azimuths[1] - azimuths[0] >= 2 * math.pi  # its base turns +-2 pi
    for phi, turn in ((-0.8, -3.1), (2.4, 3.0), (0.0, 1.0)):
        assert tracking.turn_within_base_range(phi, turn, azimuths) == turn


@pytest.mark.parametrize(
    ("phi", "turn", "expected"),
    [
        (-0.8, -3.10, -3.10 + 2 * math.pi),  # container to belt behind the base: the other way
        (2.38, 3.10, 3.10 - 2 * math.pi),  # and back
        (-0.8, 2.0, 2.0),  # the shorter way stays within the range
        (1.7, -0.5, -0.5),
    ],
)
def test_the_panda_turns_the_way_its_base_joint_can_go(phi, turn, expected) -> None:
    lo, hi = tracking._base_azimuths(PANDA)
    np.testing.assert_allclose((lo, hi), (-2.9671 - 0.1, 2.9671 - 0.1), atol=0.01)
    assert tracking.turn_within_base_range(phi, turn, (lo, hi)) == pytest.approx(expected)


def test_around_the_base_routes_a_panda_from_the_container_to_the_belt_in_front() -> None:
    X_0E = pin.SE3(np.diag([1.0, -1.0, -1.0]), np.array([0.245, -0.255, 0.25]))  # over a spot
    X_0D = pin.SE3(np.diag([1.0, -1.0, -1.0]), np.array([-0.384, 0.364, 0.22]))  # on the belt
    target = X_0E.actInv(X_0D)
    # both anticlockwise, in front: the arc never turns through the azimuth behind the arm
    # (the reference's base joint could turn the shorter way, behind, and got stuck there)
    for robot, sign in ((PANDA, 1.0), (REFERENCE, 1.0), (None, 1.0)):
        out = tracking.around_the_base(target, X_0E, True, robot=robot)
        waypoint = (X_0E * out["routed"]).translation
        turned = math.atan2(waypoint[1], waypoint[0]) - math.atan2(-0.255, 0.245)
        assert math.copysign(1.0, turned) == sign
