"""Blocks of the virtual effector e1,1: relative Cartesian motions into motor increments.

Move makes one command's motion in n_d steps: each step takes the n_d-th share of the
motion on SE(3) (`exp6(log6(motion) / n_d)`) from where the previous step aimed, solves
inverse kinematics for it by damped least squares warm-started from Θ_p, and converts the
joint change to motor shaft increments with the gear ratios.

Every block here takes the arm's description as its parameter `robot` — the real effector's
own (`robot: {device_param: robot}` in the spec): its URDF, joints and TCP frame for the
kinematics, its gear ratios for the motors; a port `vector[robot.joints]` has one element
per joint.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pinocchio as pin

from redcube.agents.a1.kinematics import ByParameter, arm_model
from redcube.blocks import transition_block

_IDENTITY = pin.SE3.Identity()


def _is_identity(motion: pin.SE3) -> bool:
    """Exactly no motion (Pinocchio compares the matrices element by element, in C++)."""
    return bool(motion == _IDENTITY)


def _gear_array(robot: Mapping[str, Any]) -> np.ndarray:
    gears = np.asarray(robot["gear_ratios"], dtype=float)
    if gears.shape != (len(robot["joints"]),) or not gears.all():
        raise ValueError("gear_ratios must be one non-zero number per joint")
    gears.flags.writeable = False  # kept and shared (ByParameter)
    return gears


_gears = ByParameter(_gear_array)
"""The gear ratios of a robot description: two blocks of e1,1 need them every 1 ms."""


@transition_block(
    reads={}, writes={"m_dp": "vector[robot.joints]"}, params=("robot",), latex=r"m_{d'} = 0"
)
def hold(robot: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """No motion: zero motor increments."""
    return {"m_dp": np.zeros(len(robot["joints"]))}


@transition_block(
    reads={"theta": "vector[robot.joints]"},
    writes={"T_0E": "pose"},
    params=("robot",),
    latex=r"{}^{0}_{E}T_c = \mathcal{K}(\Theta_p)",
)
def forward_kinematics(theta: np.ndarray, robot: Mapping[str, Any]) -> dict[str, pin.SE3]:
    """Gripper pose in frame 0 from joint positions (forward kinematics)."""
    return {"T_0E": arm_model(robot).fk(theta)}


@transition_block(
    reads={"theta_p": "vector[robot.joints]", "m": "vector[robot.joints]"},
    writes={"theta_s": "vector[robot.joints]"},
    params=("robot", "max_lag_rad"),
    latex=r"\Theta_s = G^{-1} m_c + \mathrm{clip}\left(\Theta_p - G^{-1} m_c,\ "
    r"\pm\Delta\Theta_{max}\right)",
)
def bounded_lag(
    theta_p: np.ndarray, m: np.ndarray, robot: Mapping[str, Any], max_lag_rad: float = 0.15
) -> dict[str, np.ndarray]:
    """Where the step's motion starts: the commanded joint positions Θ_p, but no farther than
    `max_lag_rad` from the measured ones (motor positions m_c over the gear ratios), joint by
    joint.

    c1 plans each relative motion from the measured gripper pose; the effector adds it to Θ_p.
    While the arm follows, the two differ by the servos' lag. When the gripper is held back
    (pressing on a cube or the belt), c1 asks again and again for the motion that has not
    happened, and Θ_p would run away from the arm — by half a metre and a half-turn of the
    wrist in 0.6 s on a dense belt — until the arm, freed, jumps to it. Bounding the lag
    bounds that.
    """
    measured = np.asarray(m, dtype=float) / _gears(robot)
    lag = np.asarray(theta_p, dtype=float) - measured
    np.minimum(np.maximum(lag, -max_lag_rad, out=lag), max_lag_rad, out=lag)  # np.clip's
    return {"theta_s": measured + lag}


@transition_block(
    reads={"motion": "pose", "n_d": "int", "theta_p": "vector[robot.joints]"},
    writes={"theta_d": "vector[robot.joints]"},
    params=("robot", "iterations", "one_step_error", "damping", "posture_rate"),
    latex=r"\Theta_d = \mathcal{K}^{-1}\!\left(\mathcal{K}(\Theta_p)\,"
    r"\exp\!\left(\tfrac{1}{n_d}\log {}^{E}T_{d',c}\right);\ \Theta_p\right)",
)
def inverse_kinematics_step(
    motion: pin.SE3,
    n_d: int,
    theta_p: np.ndarray,
    robot: Mapping[str, Any],
    iterations: int = 2,
    one_step_error: float = 0.005,
    damping: float = 1e-9,
    posture_rate: float = 0.0,
) -> dict[str, np.ndarray]:
    """Joint positions for this step's share of the relative motion, warm-started from Θ_p.

    A further iteration runs only when the error before an iteration exceeded
    `one_step_error` (a twist norm): a share of at most 1 mm and a few mrad from a warm start
    converges in one, leaving an error of the order of its square.

    An arm of more than six joints can reach a TCP pose in many ways, and steps of least
    norm let its joints wander among them: a Panda, after a few trips to the container and
    back, had its base, its upper arm and its wrist at their limits (-2.97, -1.83 and -2.97
    rad), where it reached no cube. So the first iteration also turns the joints, without
    moving the TCP, towards the robot description's `home`, each by at most `posture_rate`
    rad per step; six joints have no such freedom, and the step is what it was.
    """
    if _is_identity(motion):
        return {"theta_d": theta_p}  # no motion: nothing to solve (c1's Idle sends this)
    arm = arm_model(robot)
    share = pin.exp6(pin.log6(motion) * (1.0 / max(n_d, 1)))
    posture = None
    if posture_rate > 0.0 and arm.nq > 6:
        home = np.asarray(robot["home"], dtype=float)
        posture = np.clip(home - theta_p, -posture_rate, posture_rate)
    q, err, target = arm.ik_step(theta_p, None, damping, relative=share, posture=posture)
    for _ in range(iterations - 1):
        if err < one_step_error:
            break  # Newton-like convergence: one iteration from so close leaves ~err² behind
        q, err, _ = arm.ik_step(q, target, damping)
    return {"theta_d": q}


@transition_block(
    reads={"theta_d": "vector[robot.joints]", "theta_p": "vector[robot.joints]"},
    writes={"theta_l": "vector[robot.joints]"},
    params=("robot", "period_s", "speed_share"),
    latex=r"\Theta_l = \Theta_p + \min\left(1,\ \min_i \frac{\sigma\,\dot\theta_{i,max}\,"
    r"\Delta t}{|\Theta_{d,i} - \Theta_{p,i}|}\right)(\Theta_d - \Theta_p)",
)
def within_speed_limits(
    theta_d: np.ndarray,
    theta_p: np.ndarray,
    robot: Mapping[str, Any],
    period_s: float = 0.001,
    speed_share: float = 0.8,
) -> dict[str, np.ndarray]:
    """The step's joint positions, slowed down where a joint would go faster than
    `speed_share` of its speed limit (the URDF's, the robot description's own): every joint's
    change from Θ_p scaled by one factor, so the step keeps its direction in joint space.

    The real effector integrates the increments into its set-point, and its servos follow
    the set-point no faster than the joints' speed limits. A command faster than that piles
    up in the set-point, the arm falls more than one control step behind it, and c1, which
    predicts the arm one step behind its command, overshoots and swings about its target
    (a Panda, whose shoulder turns at 2.175 rad/s, swung ±5 cm at 1 m/s). What this step
    cannot make is not made: c1 asks again from where the arm is.
    """
    arm = arm_model(robot)
    dq = np.asarray(theta_d, dtype=float) - np.asarray(theta_p, dtype=float)
    limit = speed_share * arm.velocity_limit * period_s
    big = np.abs(dq) > limit
    if not big.any():
        return {"theta_l": theta_d}
    scale = float(np.min(limit[big] / np.abs(dq[big])))
    return {"theta_l": np.asarray(theta_p, dtype=float) + scale * dq}


@transition_block(
    reads={"theta_d": "vector[robot.joints]", "theta_p": "vector[robot.joints]"},
    writes={"m_dp": "vector[robot.joints]"},
    params=("robot",),
    latex=r"m_{d'} = G\,(\Theta_d - \Theta_p)",
)
def joints_to_motors(
    theta_d: np.ndarray, theta_p: np.ndarray, robot: Mapping[str, Any]
) -> dict[str, np.ndarray]:
    """Joint change to motor shaft increments (joint angle × gear ratio)."""
    return {"m_dp": (np.asarray(theta_d) - np.asarray(theta_p)) * _gears(robot)}


@transition_block(
    reads={"m": "vector[robot.joints]"},
    writes={"T_0E": "pose"},
    params=("robot",),
    latex=r"{}^{0}_{E}T_c = \mathcal{K}(G^{-1} m_c)",
)
def motors_to_pose(m: np.ndarray, robot: Mapping[str, Any]) -> dict[str, pin.SE3]:
    """Gripper pose from motor positions: motor to joint conversion, then forward kinematics."""
    return {"T_0E": arm_model(robot).fk(np.asarray(m) / _gears(robot))}
