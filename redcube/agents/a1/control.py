"""Blocks of the control subsystem c1: the seed's Pick and Place data flow, in SE(3).

Poses are `pinocchio.SE3`; `X_AB` is the pose of frame B in frame A (the spec's `T_A_B`).
A motion is the relative displacement of the gripper, expressed in its current frame, that
the virtual effector is to make: the gripper goes from `X_0E` to `X_0E * motion`.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from redcube.blocks import transition_block


def is_zero_motion(motion: pin.SE3) -> bool:
    """The seed's "the motion is zero": exactly the identity (the regulator returns it so)."""
    return bool(
        np.array_equal(motion.translation, np.zeros(3))
        and np.array_equal(motion.rotation, np.eye(3))
    )


@transition_block(
    reads={"X_0E": "pose", "X_0C": "pose", "X_CG": "pose"},
    writes={"X_EG": "pose"},
    latex=r"{}^{E}_{G}T_c = \left({}^{0}_{E}T_c\right)^{-1}\,{}^{0}T_{C}\,{}^{C}_{G}T_c",
)
def object_in_gripper(X_0E: pin.SE3, X_0C: pin.SE3, X_CG: pin.SE3) -> dict[str, pin.SE3]:
    """Pose of the object in the current gripper frame, from the camera's measurement."""
    return {"X_EG": X_0E.actInv(X_0C * X_CG)}


@transition_block(
    reads={"X_0E": "pose", "X_0P": "pose"},
    writes={"X_EP": "pose"},
    latex=r"{}^{E}_{P}T_c = \left({}^{0}_{E}T_c\right)^{-1}\,{}^{0}T_{P}",
)
def container_in_gripper(X_0E: pin.SE3, X_0P: pin.SE3) -> dict[str, pin.SE3]:
    """Pose of the container in the current gripper frame."""
    return {"X_EP": X_0E.actInv(X_0P)}


@transition_block(
    reads={"X_current": "pose", "X_desired": "pose"},
    writes={"error": "pose"},
    latex=r"{}^{E}T_{d,c} = {}^{E}T_{c}\,\left({}^{E}T_{d}\right)^{-1}",
)
def pose_error(X_current: pin.SE3, X_desired: pin.SE3) -> dict[str, pin.SE3]:
    """The desired gripper pose in the current gripper frame.

    With `X_current` the target's pose in the gripper frame now and `X_desired` where it
    should be, the gripper must move by `X_current * X_desired^-1`.
    """
    return {"error": X_current * X_desired.inverse()}


def stopping_step(rate: float, to_go: float, period_s: float) -> float:
    """The most one step of `period_s` may cover with `to_go` left (metres or radians) and
    still stop there, braking at `rate`: √(2·rate·to_go) · period_s."""
    return math.sqrt(2.0 * rate * to_go) * period_s


@transition_block(
    reads={"error": "pose"},
    writes={"motion": "pose", "arrived": "bool"},
    params=(
        "max_step_m",
        "max_step_rad",
        "tolerance_m",
        "tolerance_rad",
        "gain",
        "brake_mps2",
        "period_s",
        "brake_radps2",
    ),
    latex=r"{}^{E}T_{d',c} = R\left({}^{E}T_{d,c}\right)",
)
def regulator(
    error: pin.SE3,
    max_step_m: float = 0.01,
    max_step_rad: float = 0.03,
    tolerance_m: float = 0.001,
    tolerance_rad: float = 0.0175,
    gain: float = 1.0,
    brake_mps2: float = math.inf,
    period_s: float = 0.01,
    brake_radps2: float = math.inf,
) -> dict[str, object]:
    """The regulator R: the share of the error allowed in one control step.

    It takes `gain` of the error, limited separately in translation and rotation (the tip
    may move `max_step_m` per step: 1 cm in 10 ms is the seed's 1 m/s) and, with
    `brake_mps2`, to the speed from which the tip stops at the target braking at that rate
    (√(2·a·d) per `period_s`): an arm that lags its command overshoots a target it comes
    to at full speed. `brake_radps2` brakes the turn so (√(2·α·θ) per `period_s`). Within
    both tolerances the result is exactly the identity, which is what the seed's "the motion
    is zero" tests; `arrived` says so.
    """
    p = error.translation * gain
    turn = pin.log3(error.rotation)
    rot_vec = turn * gain
    to_go, to_turn = float(np.linalg.norm(error.translation)), float(np.linalg.norm(turn))
    if to_go <= tolerance_m and to_turn <= tolerance_rad:
        return {"motion": pin.SE3.Identity(), "arrived": True}
    dist, angle = float(np.linalg.norm(p)), float(np.linalg.norm(rot_vec))
    if math.isfinite(brake_mps2):
        max_step_m = min(max_step_m, stopping_step(brake_mps2, to_go, period_s))
    if math.isfinite(brake_radps2):
        max_step_rad = min(max_step_rad, stopping_step(brake_radps2, to_turn, period_s))
    p_step = p * min(1.0, max_step_m / dist) if dist > 0 else p.copy()
    r_step = pin.exp3(rot_vec * min(1.0, max_step_rad / angle)) if angle > 0 else np.eye(3)
    return {"motion": pin.SE3(r_step, p_step), "arrived": False}


@transition_block(
    reads={"motion": "pose", "w": "float", "k": "float", "w_max": "float"},
    writes={"w_e": "float"},
    latex=r"w_e = \begin{cases} w - k & {}^{E}T_{d',c} = \mathbf{1} \\ "
    r"w_{max} & \text{otherwise}\end{cases}",
)
def grip_on_arrival(motion: pin.SE3, w: float, k: float, w_max: float) -> dict[str, float]:
    """Pick's gripper: close on the cube (its width less the margin) once there, else open."""
    return {"w_e": float(w - k) if is_zero_motion(motion) else float(w_max)}


@transition_block(
    reads={"motion": "pose", "w_p": "float", "w_max": "float"},
    writes={"w_e": "float"},
    latex=r"w_e = \begin{cases} w_{max} & {}^{E}T_{d',c} = \mathbf{1} \\ "
    r"w_p & \text{otherwise}\end{cases}",
)
def release_on_arrival(motion: pin.SE3, w_p: float, w_max: float) -> dict[str, float]:
    """Place's gripper: open (drop the cube) once over the container, else keep the grip."""
    return {"w_e": float(w_max) if is_zero_motion(motion) else float(w_p)}


@transition_block(
    reads={"motion": "pose"},
    writes={"STATUS": "enum"},
    latex=r"STATUS = \begin{cases} BUSY & {}^{E}T_{d',c} = \mathbf{1} \\ "
    r"FREE & \text{otherwise}\end{cases}",
)
def busy_on_arrival(motion: pin.SE3) -> dict[str, str]:
    """Pick's status: BUSY once the grasp pose is reached (the cube is taken)."""
    return {"STATUS": "BUSY" if is_zero_motion(motion) else "FREE"}


@transition_block(
    reads={"motion": "pose"},
    writes={"STATUS": "enum"},
    latex=r"STATUS = \begin{cases} FREE & {}^{E}T_{d',c} = \mathbf{1} \\ "
    r"BUSY & \text{otherwise}\end{cases}",
)
def free_on_arrival(motion: pin.SE3) -> dict[str, str]:
    """Place's status: FREE once the release pose is reached (the cube is dropped)."""
    return {"STATUS": "FREE" if is_zero_motion(motion) else "BUSY"}
