"""The virtual effector's blocks: kinematics against PyBullet, IK steps, gearing."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.agents.a1 import effector
from redcube.agents.a1.kinematics import arm_model
from redcube.spec.load import load_spec
from tests.conftest import SPECS

ROBOT = load_spec(SPECS / "agent_a1.yaml").devices["E1"].params["robot"]
"""The reference arm's description, as the spec's real effector declares it."""
HOME = np.array(ROBOT["home"])


def test_home_pose_is_the_documented_tcp_pose():
    X = effector.forward_kinematics(HOME, ROBOT)["T_0E"]
    np.testing.assert_allclose(X.translation, [-0.05, 0.40, 0.30], atol=2e-4)
    np.testing.assert_allclose(X.rotation, np.diag([1.0, -1.0, -1.0]), atol=2e-4)


def test_forward_kinematics_agrees_with_pybullet():
    import pybullet as p

    from redcube.plant.config import resolve_urdf

    JOINT_NAMES = ROBOT["joints"]

    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(resolve_urdf(ROBOT["urdf"]), useFixedBase=True, physicsClientId=client)
        index = {
            p.getJointInfo(body, j, physicsClientId=client)[1].decode(): j
            for j in range(p.getNumJoints(body, physicsClientId=client))
        }
        tcp = next(
            j
            for j in range(p.getNumJoints(body, physicsClientId=client))
            if p.getJointInfo(body, j, physicsClientId=client)[12].decode() == "tcp"
        )
        rng = np.random.default_rng(0)
        for _ in range(20):
            q = rng.uniform(-3, 3, 6)
            for name, value in zip(JOINT_NAMES, q, strict=True):
                p.resetJointState(body, index[name], value, physicsClientId=client)
            pos = p.getLinkState(body, tcp, computeForwardKinematics=True, physicsClientId=client)[
                4
            ]
            X = effector.forward_kinematics(q, ROBOT)["T_0E"]
            np.testing.assert_allclose(X.translation, pos, atol=1e-6)
    finally:
        p.disconnect(client)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-0.01, 0.01), min_size=3, max_size=3),
    st.lists(st.floats(-0.03, 0.03), min_size=3, max_size=3),
    st.integers(1, 10),
)
def test_n_d_inverse_kinematics_shares_make_the_motion(dp, dr, n_d):
    motion = pin.SE3(pin.rpy.rpyToMatrix(*dr), np.array(dp))
    arm = arm_model(ROBOT)
    q = HOME.copy()
    for _ in range(n_d):
        q = effector.inverse_kinematics_step(motion, n_d, q, ROBOT)["theta_d"]
    err = pin.log6(arm.fk(q).actInv(arm.fk(HOME) * motion)).vector
    assert np.linalg.norm(err[:3]) < 1e-4 and np.linalg.norm(err[3:]) < 1e-3


def test_one_share_converges_in_one_iteration_to_micrometres():
    arm = arm_model(ROBOT)
    motion = pin.SE3(pin.rpy.rpyToMatrix(0, 0, 0.03), np.array([0.01, 0.0, 0.0]))
    q = effector.inverse_kinematics_step(motion, 10, HOME, ROBOT, iterations=1)["theta_d"]
    share = pin.exp6(pin.log6(motion) * 0.1)
    assert np.linalg.norm(pin.log6(arm.fk(q).actInv(arm.fk(HOME) * share)).vector) < 2e-6


def test_joint_limits_are_respected():
    arm = arm_model(ROBOT)
    q = HOME.copy()
    q[2] = arm.upper[2] - 1e-4  # elbow at its limit
    motion = pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.3]))
    out = effector.inverse_kinematics_step(motion, 1, q, ROBOT)["theta_d"]
    assert np.all(out <= arm.upper + 1e-12) and np.all(out >= arm.lower - 1e-12)


def test_gearing_both_ways():
    gears = [100, 50, 100, 10, 100, 1]
    robot = {**ROBOT, "gear_ratios": gears}
    m = effector.joints_to_motors(HOME + 0.01, HOME, robot)["m_dp"]
    np.testing.assert_allclose(m, 0.01 * np.array(gears))
    X = effector.motors_to_pose(HOME * np.array(gears), robot)["T_0E"]
    assert X.isApprox(effector.forward_kinematics(HOME, ROBOT)["T_0E"], 1e-12)
    with pytest.raises(ValueError):
        effector.joints_to_motors(HOME, HOME, {**ROBOT, "gear_ratios": [100, 0, 100, 100, 1, 1]})
    with pytest.raises(ValueError):
        effector.joints_to_motors(HOME, HOME, {**ROBOT, "gear_ratios": [100] * 5})


def test_hold_is_no_motion():
    assert not effector.hold(ROBOT)["m_dp"].any() and effector.hold(ROBOT)["m_dp"].shape == (6,)


def test_the_commanded_joints_stay_within_max_lag_of_the_measured_ones():
    gears = {**ROBOT, "gear_ratios": [100.0] * 6}
    measured = HOME.copy()
    following = HOME + np.array([0.05, -0.02, 0.0, 0.1, -0.14, 0.0])
    out = effector.bounded_lag(following, measured * 100.0, gears, max_lag_rad=0.15)["theta_s"]
    np.testing.assert_allclose(out, following)  # an arm that follows: the command as it is
    ran_away = HOME + np.array([0.0, 0.4, -1.0, 1.3, 0.0, -0.2])
    out = effector.bounded_lag(ran_away, measured * 100.0, gears, max_lag_rad=0.15)["theta_s"]
    np.testing.assert_allclose(out, HOME + np.array([0.0, 0.15, -0.15, 0.15, 0.0, -0.15]))
