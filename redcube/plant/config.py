"""The cell's configuration: where everything stands and how the devices are tuned.

World frame 0: z up, floor at z = 0, the arm's base at the origin. The belt runs along
world +x at y = 0.40, its top 0.10 m above the floor; the camera looks straight down at
the upstream half of the belt from 0.45 m above it; the container stands on the floor
beside the belt's downstream end. Every field has a default (the geometry documented in
docs/plant.md); a config is validated strictly (unknown keys are refused).

A cell has one arm `E1` (`arm`, with its `container`) and one camera `R1` (`camera`)
unless `arms` and `cameras` name several: each entry is a device of that name, an arm with
its own base pose and its own container, a camera with its own pose. `placement_problems`
says which arms stand too close to each other.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

ASSETS = Path(__file__).resolve().parent / "assets"
ARM_URDF = ASSETS / "arm.urdf"
PYBULLET_DATA = "pybullet_data:"
"""A URDF named `pybullet_data:PATH` is the file PATH of PyBullet's data folder."""


def resolve_urdf(name: str) -> str:
    """The file a robot description's `urdf` names: an absolute path; `pybullet_data:PATH`, a
    file of PyBullet's data folder (e.g. `pybullet_data:franka_panda/panda.urdf`); or else a
    file of the cell's assets (`arm.urdf`, the reference arm)."""
    if name.startswith(PYBULLET_DATA):
        import pybullet_data

        return str(Path(pybullet_data.getDataPath()) / name[len(PYBULLET_DATA) :])
    path = Path(name)
    return str(path if path.is_absolute() else ASSETS / path)


JOINT_NAMES = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)
FINGER_JOINT_NAMES = ("finger_left_joint", "finger_right_joint")
TCP_FRAME = "tcp"
MAX_OPENING_M = 0.085
"""Largest gripper opening: both fingers at their 0.0425 m limit."""

Vec3 = tuple[float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Pose(_Strict):
    """A frame in world frame 0: position (m) and roll-pitch-yaw (rad, URDF convention:
    R = Rz(yaw) · Ry(pitch) · Rx(roll))."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)

    def rotation(self) -> np.ndarray:
        """The 3x3 rotation matrix of this pose."""
        r, p, y = self.rpy
        cr, sr, cp, sp, cy, sy = (
            math.cos(r),
            math.sin(r),
            math.cos(p),
            math.sin(p),
            math.cos(y),
            math.sin(y),
        )
        return np.array(
            [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ]
        )


class ArmConfig(_Strict):
    """The real effector: its robot description (URDF, arm joints in motor order, fingers,
    TCP frame and its offset, gear ratios, home joint angles, base pose), servo tuning,
    gripper force."""

    base: Pose = Pose()
    urdf_path: str = str(ARM_URDF)
    joint_names: tuple[str, ...] = JOINT_NAMES
    finger_joint_names: tuple[str, str] = FINGER_JOINT_NAMES
    tcp_frame: str = TCP_FRAME
    tcp_offset: Pose = Pose()
    """The TCP's pose in the frame of the link `tcp_frame` names (identity: that link is the
    TCP): how a TCP is put on an arm whose URDF has none where the gripper grasps."""
    gear_ratios: tuple[float, ...] = (100.0, 100.0, 100.0, 100.0, 100.0, 100.0)
    home_q: tuple[float, ...] = (1.421, -1.8055, 1.806, -1.5713, -1.5708, -0.1498)
    """Joint angles (rad) at start: TCP at (-0.05, 0.40, 0.30) pointing down, its x along
    world +x, just downstream of the camera's view so the arm does not occlude it."""
    inertia: Literal["urdf", "shapes"] = "urdf"
    """The links' inertia tensors: the URDF's, or PyBullet's from each link's collision
    shapes and mass (`shapes`: for a URDF whose inertias are placeholders, such as
    pybullet_data's Panda, 0.1 kg·m² on every link, which no 12 N·m wrist turns in time)."""
    position_gain: float = Field(default=0.3, gt=0.0, le=1.0)
    velocity_gain: float = Field(default=1.0, ge=0.0, le=2.0)
    finger_force_n: float = Field(default=20.0, gt=0.0, le=200.0)
    """Squeeze force of each finger's drive; the grasp holds while
    2 · mu_finger · mu_cube · F >= m · (g + a)."""
    finger_speed_mps: float = Field(default=0.1, gt=0.0, le=1.0)
    """Speed of each finger (the opening changes twice as fast)."""
    finger_friction: float = Field(default=1.0, gt=0.0, le=2.0)
    gear_erp: float = Field(default=0.1, gt=0.0, le=1.0)
    gear_max_force_n: float = Field(default=20.0, gt=0.0, le=500.0)

    @field_validator("urdf_path")
    @classmethod
    def _resolved(cls, value: str) -> str:
        return resolve_urdf(value)

    @model_validator(mode="after")
    def _check(self) -> ArmConfig:
        n = len(self.joint_names)
        if not 1 <= n <= 12 or len(set(self.joint_names)) != n:
            raise ValueError("joint_names: one to twelve distinct joints")
        if len(self.gear_ratios) != n:
            raise ValueError(f"gear_ratios: one per joint ({n}), not {len(self.gear_ratios)}")
        if len(self.home_q) != n:
            raise ValueError(f"home_q: one angle per joint ({n}), not {len(self.home_q)}")
        if any(g <= 0 for g in self.gear_ratios):
            raise ValueError("gear_ratios: every ratio must be positive")
        problem = urdf_problem(
            self.urdf_path, (*self.joint_names, *self.finger_joint_names), self.tcp_frame
        )
        if problem:
            raise ValueError(problem)
        return self


def urdf_problem(path: str, joints: tuple[str, ...], link: str) -> str | None:
    """What is wrong with a URDF for these joints and this TCP link (read as XML, nothing
    loaded), or None."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        return f"urdf: cannot read {path}: {exc}"
    have_joints = {j.get("name") for j in root.iter("joint")}
    have_links = {k.get("name") for k in root.iter("link")}
    missing = [j for j in joints if j not in have_joints]
    if missing:
        return f"urdf: {Path(path).name} has no joint {', '.join(missing)}"
    if link not in have_links:
        return f"urdf: {Path(path).name} has no link {link!r} (the TCP frame)"
    return None


class BeltConfig(_Strict):
    """The belt: `pose` is the centre of its top surface, x along the direction of travel
    (only yaw may be non-zero: the belt is level); its height is pose z."""

    pose: Pose = Pose(xyz=(-0.10, 0.40, 0.10))
    length: float = Field(default=1.10, gt=0.2, le=5.0)
    width: float = Field(default=0.24, gt=0.05, le=1.0)
    slat_pitch: float = Field(default=0.05, gt=0.005, le=0.2)
    slat_thickness: float = Field(default=0.02, gt=0.001, le=0.1)
    friction: float = Field(default=0.8, gt=0.0, le=2.0)
    spawn_margin: float = Field(default=0.04, ge=0.0, le=0.5)
    """Gap between the belt's start and the upstream face of a newly spawned cube."""
    carrier: Literal["box", "slats"] = "box"
    """What carries the cubes: one collision box moving at the belt's speed and put back
    each step, the slats drawn only (`box`); or the ring of physical slats (`slats`). The
    camera sees the same slats either way (see redcube/plant/belt.py)."""

    @model_validator(mode="after")
    def _check(self) -> BeltConfig:
        if self.pose.rpy[0] != 0.0 or self.pose.rpy[1] != 0.0:
            raise ValueError("belt pose: roll and pitch must be 0 (the belt is level)")
        return self


class ContainerConfig(_Strict):
    """An open box on the floor: `pose` is the centre of its inside bottom face."""

    pose: Pose = Pose(xyz=(0.35, -0.15, 0.0))
    inner_size: tuple[float, float] = (0.30, 0.30)
    wall_height: float = Field(default=0.12, gt=0.02, le=1.0)
    wall_thickness: float = Field(default=0.01, gt=0.002, le=0.1)


class CameraConfig(_Strict):
    """A pinhole RGB camera. `pose` is the optical frame in OpenCV convention (x right,
    y down, z forward); the default looks straight down with image rows along the belt."""

    width: int = Field(default=640, ge=16, le=4096)
    height: int = Field(default=480, ge=16, le=4096)
    fov_deg: float = Field(default=45.0, gt=1.0, lt=170.0)
    """Vertical field of view."""
    pose: Pose = Pose(xyz=(-0.25, 0.40, 0.55), rpy=(math.pi, 0.0, math.pi / 2))
    near: float = Field(default=0.05, gt=0.0)
    far: float = Field(default=2.0, gt=0.0)
    render: Literal["composited", "full"] = "composited"
    """How frames are rendered: `composited` (the belt's picture put together from
    pictures rendered once, only the arm, gripper and cubes rendered each frame, in windows
    around them: the same pixels at a few per cent of the cost) or `full` (TinyRenderer
    draws the whole scene every frame: the reference). A pose from which the belt's picture
    is not a function of its travel is rendered in full, with a warning."""

    @model_validator(mode="after")
    def _check(self) -> CameraConfig:
        if self.far <= self.near:
            raise ValueError("camera: far must be greater than near")
        return self


class ArmEntry(ArmConfig):
    """One arm of several (`arms`): the arm's settings and its own container."""

    container: ContainerConfig = ContainerConfig()


DEVICE_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
"""What an arm or a camera may be called: a device name of the spec."""
SHOULDER_REACH_M = 0.20
"""How far from its base's axis the arm's shoulder reaches as it turns (the shoulder
link's cylinder, 0.06 m in radius, ends 0.136 m from the axis): nothing else stands there."""
MIN_ARM_SPACING_M = 2 * SHOULDER_REACH_M
"""Two arms' bases closer than this (horizontally) overlap where their shoulders turn."""
CONTAINER_CLEARANCE_M = 0.15
"""How close (horizontally) a container's outer wall may come to an arm's base axis: the
shoulder link sweeps 0.136 m round the axis between 0.03 and 0.15 m above the floor, where
the walls are (the default container's nearest wall is 0.19 m from the arm's axis)."""


class PhysicsConfig(_Strict):
    """Solver settings; the step is fixed at 1 ms (docs/plant.md, "Physics and the measured
    reasons", has the measurements)."""

    solver_iterations: int = Field(default=50, ge=1, le=500)
    gravity: float = Field(default=-9.81, le=0.0, ge=-20.0)


class CellConfig(_Strict):
    """Everything about the cell that is not the scenario: geometry, devices, physics."""

    arm: ArmConfig = ArmConfig()
    belt: BeltConfig = BeltConfig()
    container: ContainerConfig = ContainerConfig()
    camera: CameraConfig = CameraConfig()
    physics: PhysicsConfig = PhysicsConfig()
    arms: dict[str, ArmEntry] | None = None
    """Several arms, by device name, each with its own container (instead of `arm` and
    `container`, which are then the defaults of nothing and may not be given)."""
    cameras: dict[str, CameraConfig] | None = None
    """Several cameras, by device name (instead of `camera`)."""

    @model_validator(mode="after")
    def _check_devices(self) -> CellConfig:
        problems = layout_problems({k: getattr(self, k) for k in self.model_fields_set})
        if problems:
            raise ValueError(problems[0][1])
        return self

    def arm_layout(self) -> dict[str, tuple[ArmConfig, ContainerConfig]]:
        """Every arm by device name, with its container: `E1` alone unless `arms` is given."""
        if self.arms is None:
            return {"E1": (self.arm, self.container)}
        return {name: (entry, entry.container) for name, entry in self.arms.items()}

    def camera_layout(self) -> dict[str, CameraConfig]:
        """Every camera by device name: `R1` alone unless `cameras` is given."""
        if self.cameras is None:
            return {"R1": self.camera}
        return dict(self.cameras)

    @property
    def urdf_path(self) -> str:
        """The arm's URDF (primitives only; loads in PyBullet and Pinocchio)."""
        return self.arm.urdf_path

    @property
    def tcp_frame(self) -> str:
        """Name of the TCP link/frame: grasp centre, z out of the gripper."""
        return self.arm.tcp_frame

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The arm joints in motor order (m_c[i] belongs to joint_names[i])."""
        return self.arm.joint_names


def placement_problems(cfg: CellConfig) -> list[tuple[tuple[str, ...], str]]:
    """(where in the cell's parameters, what is wrong) for every arm whose base stands
    closer than MIN_ARM_SPACING_M to an earlier arm's, or (in a cell of `arms`) closer than
    CONTAINER_CLEARANCE_M to a container's outer wall (horizontal distances)."""
    out: list[tuple[tuple[str, ...], str]] = []
    arms = list(cfg.arm_layout().items())
    for i, (name, (arm, _)) in enumerate(arms):
        for owner, (_, box) in arms if cfg.arms is not None else ():
            gap = _to_box(arm.base.xyz, box)
            if gap < CONTAINER_CLEARANCE_M:
                out.append(
                    (
                        ("arms", name, "base"),
                        f"arm {name}'s base stands {gap:.3f} m from arm {owner}'s container "
                        f"(its outer wall): at least {CONTAINER_CLEARANCE_M:.2f} m, where the "
                        "arm's shoulder turns",
                    )
                )
        for other, (earlier, _) in arms[:i]:
            gap = math.dist(arm.base.xyz[:2], earlier.base.xyz[:2])
            if gap < MIN_ARM_SPACING_M:
                out.append(
                    (
                        ("arms", name, "base"),
                        f"arm {name}'s base stands {gap:.3f} m from arm {other}'s: arms must "
                        f"stand at least {MIN_ARM_SPACING_M:.2f} m apart (where their "
                        "shoulders turn)",
                    )
                )
                break
    return out


def device_names(data: Any) -> tuple[list[str], list[str]]:
    """The arms' and the cameras' device names that cell parameters (as given, unchecked)
    name: `arms` and `cameras` where they are mappings, else E1 and R1."""
    data = data if isinstance(data, Mapping) else {}
    arms, cameras = data.get("arms"), data.get("cameras")
    return (
        [str(k) for k in arms] if isinstance(arms, Mapping) and arms else ["E1"],
        [str(k) for k in cameras] if isinstance(cameras, Mapping) and cameras else ["R1"],
    )


def layout_problems(data: Mapping[str, Any]) -> list[tuple[tuple[str, ...], str, bool, str]]:
    """(where, what is wrong, whether a key is to blame, a hint) for cell parameters that name
    their arms and cameras wrongly: `arms` with `arm` or `container`, `cameras` with
    `camera`, none named, a name that is not a device name, one name for two devices."""
    out: list[tuple[tuple[str, ...], str, bool, str]] = []
    kinds = (("arms", ("arm", "container"), "arm"), ("cameras", ("camera",), "camera"))
    for many, one, what in kinds:
        entries = data.get(many)
        if entries is None:
            continue
        if isinstance(entries, Mapping) and not entries:
            first = "E1" if what == "arm" else "R1"
            out.append(
                ((many,), f"{many}: name at least one {what}", False, f"{many}: {{{first}: {{}}}}")
            )
        for key in one:
            if key in data:
                out.append(
                    (
                        (key,),
                        f"give either '{many}' or '{key}': with '{many}' each {what} has its "
                        f"own settings{' and container' if what == 'arm' else ''}",
                        True,
                        f"move these settings into each entry of '{many}'",
                    )
                )
        if isinstance(entries, Mapping):
            for name in entries:
                if not isinstance(name, str) or not DEVICE_NAME.match(name):
                    out.append(
                        (
                            (many, str(name)),
                            f"'{name}' is not a device name",
                            True,
                            "a device name is a letter, then letters, digits or _ (e.g. E2)",
                        )
                    )
    arms, cameras = device_names(data)
    for name in sorted(set(arms) & set(cameras)):
        out.append(
            (
                ("cameras", name),
                f"'{name}' names both an arm and a camera",
                True,
                "every device has its own name",
            )
        )
    return out


def _to_box(xyz: Vec3, box: ContainerConfig) -> float:
    """Horizontal distance from a point to a container's outer walls (0 inside)."""
    local = box.pose.rotation().T @ (np.array(xyz, dtype=float) - np.array(box.pose.xyz))
    hx = box.inner_size[0] / 2 + box.wall_thickness
    hy = box.inner_size[1] / 2 + box.wall_thickness
    return math.hypot(max(abs(local[0]) - hx, 0.0), max(abs(local[1]) - hy, 0.0))
