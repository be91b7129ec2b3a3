"""PyBullet and Pinocchio agree on the arm's kinematics; the home pose is as documented."""

from __future__ import annotations

import numpy as np
import pybullet as p

from redcube.agents.a1.kinematics import ArmModel
from redcube.plant import CellConfig
from redcube.plant.arm import joint_map, link_index


def _pybullet_frame(cell, q: np.ndarray, opening: float) -> tuple[np.ndarray, np.ndarray]:
    names = joint_map(cell.client, cell.arm.body)
    for name, value in zip(cell.config.joint_names, q, strict=True):
        p.resetJointState(cell.arm.body, names[name], float(value), physicsClientId=cell.client)
    for name in cell.config.arm.finger_joint_names:
        p.resetJointState(cell.arm.body, names[name], opening / 2, physicsClientId=cell.client)
    return cell.tcp_pose()


def test_forward_kinematics_agree_at_random_configurations(make_cell) -> None:
    rng = np.random.default_rng(7)
    base = {"xyz": [0.1, -0.2, 0.05], "rpy": [0, 0, 0.4]}
    config = CellConfig.model_validate({"arm": {"base": base}})
    cell = make_cell(config=config)
    model = ArmModel.from_config(config)
    worst_pos = worst_rot = 0.0
    for _ in range(200):
        q = rng.uniform(-np.pi, np.pi, 6)
        opening = rng.uniform(0.0, 0.085)
        pos, rot = _pybullet_frame(cell, q, opening)
        ref = model.tcp(q)
        worst_pos = max(worst_pos, float(np.linalg.norm(pos - ref.translation)))
        worst_rot = max(worst_rot, float(np.abs(rot - ref.rotation).max()))
    assert worst_pos < 1e-6
    assert worst_rot < 1e-6


def test_every_link_frame_agrees(make_cell) -> None:
    import pinocchio as pin

    cell = make_cell()
    model = ArmModel.from_config(cell.config)
    q = np.array([0.3, -1.1, 1.4, -0.7, 0.9, 2.0])
    _pybullet_frame(cell, q, 0.0)  # the model's fingers are locked at 0
    pin.framesForwardKinematics(model.model, model.data, q)
    for frame in model.model.frames:
        if frame.type != pin.FrameType.BODY or frame.name == "base_link":
            continue
        link = link_index(cell.client, cell.arm.body, frame.name)
        state = p.getLinkState(cell.arm.body, link, computeForwardKinematics=1,
                               physicsClientId=cell.client)
        ref = model.data.oMf[model.model.getFrameId(frame.name)].translation
        assert np.linalg.norm(np.array(state[4]) - ref) < 1e-6, frame.name


def test_home_pose_points_down_just_downstream_of_the_view(make_cell) -> None:
    cell = make_cell()
    pos, rot = cell.tcp_pose()
    assert np.allclose(pos, [-0.05, 0.40, 0.30], atol=2e-4)
    assert rot[:, 2] @ np.array([0.0, 0.0, -1.0]) > 0.99999
    cam_pos, _ = cell.camera_pose()
    assert pos[0] > cam_pos[0] + 0.15


def _ik(model: ArmModel, q: np.ndarray, target) -> tuple[np.ndarray, float]:
    import pinocchio as pin

    for _ in range(200):
        err = pin.log6(model.tcp(q).actInv(target)).vector
        if np.linalg.norm(err) < 1e-10:
            break
        jac = model.tcp_jacobian(q)
        q = q + np.linalg.solve(jac.T @ jac + 1e-9 * np.eye(6), jac.T @ err)
    return q, float(np.linalg.norm(model.tcp(q).translation - target.translation))


def test_the_seen_belt_is_reachable_with_the_gripper_down(make_cell) -> None:
    """Every cube position the camera can see, at grasp and hover height, has an IK
    solution with the TCP pointing down, inside the joint limits, from the home pose."""
    import pinocchio as pin

    cell = make_cell()
    model = ArmModel.from_config(cell.config)
    cam, _ = cell.camera_pose()
    top = cell.config.belt.pose.xyz[2]
    half_view = (cam[2] - top) * np.tan(np.radians(cell.config.camera.fov_deg) / 2)
    down = np.diag([1.0, -1.0, -1.0])
    belt_y = cell.config.belt.pose.xyz[1]
    for dx in (-half_view, 0.0, half_view):
        for lateral in (-0.05, 0.05):
            for height in (0.015, 0.03, 0.13):
                point = np.array([cam[0] + dx, belt_y + lateral, top + height])
                q, error = _ik(model, np.array(cell.config.arm.home_q), pin.SE3(down, point))
                assert error < 1e-6, point
                assert np.all(np.abs(q) <= np.array([2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi,
                                                     2 * np.pi, 2 * np.pi])), (point, q)
