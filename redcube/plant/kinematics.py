"""Pinocchio model of the arm, for tests and for checking the cell's geometry.

The agent's own kinematics (its inverse kinematics in particular) belongs to the agent;
this module only offers the model and forward kinematics of the TCP, with the joint
order of the cell (joints are mapped by name, never by index).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from redcube.plant.config import CellConfig


@dataclass
class ArmModel:
    """A Pinocchio model of the arm placed at the cell's base pose."""

    model: pin.Model
    data: pin.Data
    tcp_id: int
    q_index: list[int]
    """Index in Pinocchio's q of each of the cell's six joints, in the cell's order."""
    finger_index: list[int]
    base: pin.SE3

    @classmethod
    def from_config(cls, config: CellConfig | None = None, arm: str | None = None) -> ArmModel:
        """Build the model from the cell's URDF, base pose and joint names (of the arm
        named, default the first)."""
        config = config or CellConfig()
        layout = config.arm_layout()
        cfg = layout[arm if arm is not None else next(iter(layout))][0]
        model = pin.buildModelFromUrdf(cfg.urdf_path)
        index = [model.idx_qs[model.getJointId(n)] for n in cfg.joint_names]
        fingers = [model.idx_qs[model.getJointId(n)] for n in cfg.finger_joint_names]
        base = pin.SE3(cfg.base.rotation(), np.array(cfg.base.xyz))
        return cls(model, model.createData(), model.getFrameId(cfg.tcp_frame), index, fingers, base)

    def full_q(self, q: np.ndarray, opening: float = 0.0) -> np.ndarray:
        """Pinocchio's configuration vector for six arm joints and a gripper opening."""
        full = pin.neutral(self.model)
        full[self.q_index] = np.asarray(q, dtype=float)
        full[self.finger_index] = opening / 2
        return full

    def tcp(self, q: np.ndarray) -> pin.SE3:
        """World pose of the TCP frame at joint angles q (cell order)."""
        pin.framesForwardKinematics(self.model, self.data, self.full_q(q))
        return self.base * self.data.oMf[self.tcp_id]

    def tcp_jacobian(self, q: np.ndarray) -> np.ndarray:
        """6x6 TCP Jacobian in the TCP's local frame, columns in cell joint order."""
        full = self.full_q(q)
        pin.computeJointJacobians(self.model, self.data, full)
        pin.updateFramePlacements(self.model, self.data)
        jac = pin.getFrameJacobian(self.model, self.data, self.tcp_id, pin.LOCAL)
        return jac[:, self.q_index]
