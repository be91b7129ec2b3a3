"""The arm's kinematic model (Pinocchio): the one model of the arm, for the effector's blocks,
for the plant's tests and for checking the cell's geometry.

It is built from a robot description — the URDF, the arm's joints in motor order, the TCP
frame — the one the spec's real effector declares in its parameters (`robot`, see
docs/plant.md) and hands to the blocks; the model is reduced to the arm's joints, every
other joint (the fingers) locked at its neutral value. `fk` gives the TCP in the arm's base
frame, which is the agent's frame 0; `tcp` in the world, the base pose applied. `ArmModel`
is immutable in use; its `data` is scratch space reused between calls, which is safe because
the interpreter is single-threaded.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any, Generic, TypeVar

import eigenpy
import numpy as np
import pinocchio as pin

from redcube.plant.config import resolve_urdf

T = TypeVar("T")


class ArmModel:
    """Forward kinematics and one damped-least-squares step of inverse kinematics."""

    def __init__(
        self,
        urdf: str,
        joints: Sequence[str],
        tcp: str,
        base: pin.SE3 | None = None,
        tcp_offset: pin.SE3 | None = None,
    ) -> None:
        full = pin.buildModelFromUrdf(urdf)
        missing = [n for n in joints if not full.existJointName(n)]
        if missing:
            raise ValueError(f"{urdf}: no joint {', '.join(missing)}")
        lock = [full.getJointId(n) for n in full.names[1:] if n not in joints]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        names = list(self.model.names[1:])
        if names != list(joints):
            raise ValueError(f"{urdf}: arm joints are {names}, expected {list(joints)}")
        if not self.model.existFrame(tcp):
            raise ValueError(f"{urdf}: no frame {tcp!r}")
        if tcp_offset is not None:  # the TCP fixed to a link, `tcp_offset` from it
            link = self.model.frames[self.model.getFrameId(tcp)]
            tcp = f"{tcp}+tcp_offset"
            self.model.addFrame(
                pin.Frame(
                    tcp,
                    link.parentJoint,
                    self.model.getFrameId(link.name),
                    link.placement * tcp_offset,
                    pin.FrameType.OP_FRAME,
                )
            )
        self.joints = tuple(joints)
        self.nq = len(self.joints)
        self.data = self.model.createData()
        self.tcp_id = self.model.getFrameId(tcp)
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.velocity_limit = self.model.velocityLimit.copy()
        """The joints' speed limits (rad/s), the URDF's; read once (the model's attribute is
        a new array at every read)."""
        self.base = pin.SE3.Identity() if base is None else base

    @classmethod
    def from_config(cls, config: Any = None, arm: str | None = None) -> ArmModel:
        """The model of an arm of the cell (`redcube.plant.CellConfig`; the one named, default
        the first), placed at its base pose."""
        from redcube.plant.config import CellConfig

        layout = (config or CellConfig()).arm_layout()
        cfg = layout[arm if arm is not None else next(iter(layout))][0]
        base = pin.SE3(cfg.base.rotation(), np.array(cfg.base.xyz))
        offset = cfg.tcp_offset
        tcp_offset = (
            None if offset == type(offset)() else pin.SE3(offset.rotation(), np.array(offset.xyz))
        )
        return cls(cfg.urdf_path, cfg.joint_names, cfg.tcp_frame, base, tcp_offset)

    def tcp(self, q: np.ndarray) -> pin.SE3:
        """World pose of the TCP at joint positions q: the base pose times `fk`."""
        return self.base * self.fk(np.asarray(q, dtype=float))

    def tcp_jacobian(self, q: np.ndarray) -> np.ndarray:
        """The TCP's 6 x nq Jacobian in the TCP's own frame."""
        pin.computeJointJacobians(self.model, self.data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.model, self.data)
        return pin.getFrameJacobian(self.model, self.data, self.tcp_id, pin.LOCAL)

    def fk(self, q: np.ndarray) -> pin.SE3:
        """Pose of the TCP in frame 0 at joint positions q."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.SE3(pin.updateFramePlacement(self.model, self.data, self.tcp_id))

    def ik_step(
        self,
        q: np.ndarray,
        target: pin.SE3 | None,
        damping: float,
        relative: pin.SE3 | None = None,
        posture: np.ndarray | None = None,
    ) -> tuple[np.ndarray, float, pin.SE3]:
        """One damped-least-squares iteration towards `target`; new q, the error norm before
        it, and the target. With `relative` instead of a target, the target is X(q) · relative
        (one kinematics pass serves both).

        The error is `log6(X(q)^-1 target)` in the TCP's local frame. The damping grows as the
        arm nears a singularity (manipulability sqrt(det J J^T) below `SINGULAR_W`, Nakamura's
        rule), so the step stays bounded there. The 6x6 solve uses Eigen's LDLT (eigenpy),
        several times cheaper than numpy's for so small a system.

        `posture`, for an arm of more than six joints, is a joint step that the iteration
        adds projected onto the Jacobian's null space (I - J⁺J), where it moves the joints
        without moving the TCP; an arm of six joints has no such space, and it is ignored.
        """
        pin.computeJointJacobians(self.model, self.data, q)  # forward kinematics included
        current = pin.updateFramePlacement(self.model, self.data, self.tcp_id)
        J = pin.getFrameJacobian(self.model, self.data, self.tcp_id, pin.LOCAL)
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
        if posture is not None and self.nq > 6:
            q_next += posture - J.T @ ldlt.solve(J @ posture).ravel()
        np.minimum(np.maximum(q_next, self.lower, out=q_next), self.upper, out=q_next)
        return q_next, math.sqrt(float(err @ err)), target


SINGULAR_W = 0.01
"""Manipulability below which the damping grows (the home pose has about 0.08)."""
SINGULAR_DAMPING = 1e-3


@lru_cache(maxsize=8)
def _cached(urdf: str, joints: tuple[str, ...], tcp: str, offset: str) -> ArmModel:
    if not Path(urdf).is_file():
        raise FileNotFoundError(f"arm description not found: {urdf}")
    from redcube.spec.types import pose_from_yaml

    tcp_offset = None if offset == "null" else pose_from_yaml(json.loads(offset))
    return ArmModel(urdf, joints, tcp, tcp_offset=tcp_offset)


class ByParameter(Generic[T]):
    """What a block makes of a robot description, made once per description: kept by the
    identity of a frozen one (the read-only mapping the interpreter hands the blocks, which
    never changes), so that e1,1's blocks, called every 1 ms, do not make it again (the
    model's key alone, its URDF's path resolved and its TCP offset as JSON, took 6-10 us).
    Any other mapping is made from afresh."""

    def __init__(self, make: Callable[[Mapping[str, Any]], T]) -> None:
        self._make = make
        self._kept: dict[int, tuple[Mapping[str, Any], T]] = {}

    def __call__(self, robot: Mapping[str, Any]) -> T:
        frozen = isinstance(robot, MappingProxyType)  # read-only all the way down
        if frozen:
            hit = self._kept.get(id(robot))
            if hit is not None and hit[0] is robot:
                return hit[1]
        value = self._make(robot)
        if frozen:
            if len(self._kept) >= 32:
                self._kept.clear()
            self._kept[id(robot)] = (robot, value)  # holding it keeps its id from reuse
        return value


def _model_of(robot: Mapping[str, Any]) -> ArmModel:
    offset = robot.get("tcp_offset")
    key = "null" if offset is None else json.dumps(_plain(offset), sort_keys=True)
    return _cached(resolve_urdf(robot["urdf"]), tuple(robot["joints"]), robot["tcp"], key)


_MODELS = ByParameter(_model_of)


def arm_model(robot: Mapping[str, Any]) -> ArmModel:
    """The ArmModel of a robot description (the real effector's `robot` parameter: `urdf`,
    `joints`, `tcp` and `tcp_offset`, the TCP's pose in the frame `tcp` names, as a pose
    is written in a spec), built once."""
    return _MODELS(robot)


def _plain(value: Any) -> Any:
    """A block parameter as plain data (the interpreter hands blocks read-only mappings and
    tuples)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value
