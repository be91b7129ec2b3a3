"""The arm's kinematic model as the agent knows it (Pinocchio), shared by the effector blocks.

The model is read once per URDF from the arm's description file that ships with the package
(the controller's copy of the real arm's datasheet) and reduced to the six arm joints, the
fingers locked open. `ArmModel` is immutable in use; its `data` is scratch space reused
between calls, which is safe because the interpreter is single-threaded.
"""

from __future__ import annotations

import math
from functools import lru_cache
from importlib import resources
from pathlib import Path

import eigenpy
import numpy as np
import pinocchio as pin

ARM_JOINTS = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)
TCP = "tcp"


def default_urdf() -> str:
    return str(resources.files("redcube.plant").joinpath("assets/arm.urdf"))


class ArmModel:
    """Forward kinematics and one damped-least-squares step of inverse kinematics."""

    def __init__(self, urdf: str) -> None:
        full = pin.buildModelFromUrdf(urdf)
        lock = [full.getJointId(n) for n in full.names[1:] if n not in ARM_JOINTS]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        names = list(self.model.names[1:])
        if names != list(ARM_JOINTS):
            raise ValueError(f"{urdf}: arm joints are {names}, expected {list(ARM_JOINTS)}")
        self.data = self.model.createData()
        self.tcp = self.model.getFrameId(TCP)
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()

    def fk(self, q: np.ndarray) -> pin.SE3:
        """Pose of the TCP in frame 0 at joint positions q."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.SE3(pin.updateFramePlacement(self.model, self.data, self.tcp))

    def ik_step(
        self, q: np.ndarray, target: pin.SE3 | None, damping: float, relative: pin.SE3 | None = None
    ) -> tuple[np.ndarray, float, pin.SE3]:
        """One damped-least-squares iteration towards `target`; new q, the error norm before
        it, and the target. With `relative` instead of a target, the target is X(q) · relative
        (one kinematics pass serves both).

        The error is `log6(X(q)^-1 target)` in the TCP's local frame. The damping grows as the
        arm nears a singularity (manipulability sqrt(det J J^T) below `SINGULAR_W`, Nakamura's
        rule), so the step stays bounded there. The 6x6 solve uses Eigen's LDLT (eigenpy),
        several times cheaper than numpy's for so small a system.
        """
        pin.computeJointJacobians(self.model, self.data, q)  # forward kinematics included
        current = pin.updateFramePlacement(self.model, self.data, self.tcp)
        J = pin.getFrameJacobian(self.model, self.data, self.tcp, pin.LOCAL)
        if target is None:
            assert relative is not None
            target = current * relative
            err = pin.log6(relative).vector
        else:
            err = pin.log6(current.actInv(target)).vector
        JJt = J @ J.T
        if damping:
            JJt.flat[::7] += damping  # the diagonal, without a temporary matrix
        ldlt = eigenpy.LDLT(JJt)
        w2 = math.prod(ldlt.vectorD().tolist())
        if w2 < SINGULAR_W * SINGULAR_W:
            w = math.sqrt(max(w2, 0.0))
            JJt.flat[::7] += SINGULAR_DAMPING * (1.0 - w / SINGULAR_W) ** 2
            ldlt = eigenpy.LDLT(JJt)
        q_next = q + J.T @ ldlt.solve(err).ravel()
        np.minimum(np.maximum(q_next, self.lower, out=q_next), self.upper, out=q_next)
        return q_next, math.sqrt(float(err @ err)), target


SINGULAR_W = 0.01
"""Manipulability below which the damping grows (the home pose has about 0.08)."""
SINGULAR_DAMPING = 1e-3


@lru_cache(maxsize=4)
def arm_model(urdf: str | None = None) -> ArmModel:
    """The ArmModel of `urdf` (default: the packaged arm), built once."""
    path = urdf or default_urdf()
    if not Path(path).is_file():
        raise FileNotFoundError(f"arm description not found: {path}")
    return ArmModel(path)
