"""Stand-ins for the effector's and receptor's blocks: right declarations, trivial values."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from redcube.blocks import transition_block


@transition_block(reads={}, writes={"m_dp": "vector[6]"})
def hold() -> dict[str, np.ndarray]:
    """No motion."""
    return {"m_dp": np.zeros(6)}


@transition_block(reads={"theta": "vector[6]"}, writes={"T_0E": "pose"})
def forward_kinematics(theta: np.ndarray) -> dict[str, pin.SE3]:
    """The gripper's pose (always the origin here)."""
    return {"T_0E": pin.SE3.Identity()}


@transition_block(
    reads={"motion": "pose", "n_d": "int", "theta_p": "vector[6]"},
    writes={"theta_d": "vector[6]", "dtheta": "vector[6]"},
)
def inverse_kinematics_step(
    motion: pin.SE3, n_d: int, theta_p: np.ndarray
) -> dict[str, np.ndarray]:
    """The joints for this step's share of the motion (no change here)."""
    return {"theta_d": theta_p.copy(), "dtheta": np.zeros(6)}


@transition_block(
    reads={"dtheta": "vector[6]"}, writes={"m_dp": "vector[6]"}, params=("gear_ratios",)
)
def joints_to_motors(dtheta: np.ndarray, gear_ratios: list[float]) -> dict[str, np.ndarray]:
    """Joint increments to motor increments."""
    return {"m_dp": dtheta * np.asarray(gear_ratios, dtype=float)}


@transition_block(reads={"m": "vector[6]"}, writes={"T_0E": "pose"}, params=("gear_ratios",))
def motors_to_pose(m: np.ndarray, gear_ratios: list[float]) -> dict[str, pin.SE3]:
    """Motor positions to the gripper's pose (always the origin here)."""
    return {"T_0E": pin.SE3.Identity()}


@transition_block(reads={"image": "image"}, writes={"found": "bool", "T_CG": "pose", "w": "float"})
def measure_red_cube(image: np.ndarray) -> dict[str, object]:
    """Nothing is ever found."""
    return {"found": False, "T_CG": pin.SE3.Identity(), "w": 0.0}
