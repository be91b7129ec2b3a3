"""Cubes: what the scenario draws for each one, its record, and its body in PyBullet.

Each cube's properties are drawn in a fixed order from the cube generator alone, so the
sequence of cubes depends only on the seed, not on what the agent does or on how often
the camera is read.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
import pybullet as p

from redcube.plant.scenario import CubesSpec

OUTCOMES = ("binned", "missed", "dropped", "on_belt", "held")
"""Final outcomes; `on_belt` and `held` only when the time cap stopped the run."""


@dataclass(frozen=True)
class CubeDraw:
    """One cube as the scenario drew it (before it exists in the simulation)."""

    color: str
    rgb: tuple[float, float, float]
    target: bool
    size_m: float
    yaw_deg: float
    lateral_m: float
    gap_m: float
    """Distance along the belt from the previous cube (unused for the first)."""


def draw_cube(spec: CubesSpec, rng: np.random.Generator) -> CubeDraw:
    """Draw the next cube: gap, colour, size, yaw, lateral offset (always in that order)."""
    gap = float(rng.uniform(*spec.spacing_m))
    weights = np.array([c.weight for c in spec.colors], dtype=float)
    kind = spec.colors[int(rng.choice(len(spec.colors), p=weights / weights.sum()))]
    if spec.sizes_m is not None:
        size = float(spec.sizes_m[int(rng.integers(len(spec.sizes_m)))])
    else:
        size = float(rng.uniform(*spec.size_m))
    yaw = float(rng.uniform(*spec.yaw_deg))
    lateral = float(rng.uniform(*spec.lateral_m))
    return CubeDraw(kind.name, kind.rgb, kind.target, size, yaw, lateral, gap)


@dataclass
class CubeRecord:
    """A cube's scoring record (ground truth, for the report; never shown to the agent).

    Times are seconds of simulated time. `grasp_s` is the first moment both fingers held
    it off the belt; `grasp_error_mm` is the TCP-to-cube-centre distance when both fingers
    first touched it in that grasp; `release_s` is when the last grasp's contacts were lost.
    In a cell of several arms, `grasped_by`, `binned_by` and `shared` say which arms.
    """

    id: int
    color: str
    target: bool
    size_m: float
    spawn_s: float
    yaw_deg: float
    lateral_m: float
    mass_kg: float
    belt_speed_mps: float | None = None  # the belt's speed when the cube was spawned
    outcome: str = "on_belt"
    final: bool = False
    end_s: float | None = None
    grasp_s: float | None = None
    release_s: float | None = None
    grasp_error_mm: float | None = None
    rgb: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))
    grasped_by: list[str] = field(default_factory=list)
    """The arms that lifted it, in order, each once."""
    binned_by: str | None = None
    """The arm whose container it lies in, if binned."""
    shared: bool = False
    """Taken by two arms: lifted by both, or touched by one while the other held it."""

    def as_dict(self) -> dict[str, object]:
        """Plain data for reports and JSON."""
        return asdict(self)


def create_cube_body(
    client: int,
    draw: CubeDraw,
    position: np.ndarray,
    belt_yaw: float,
    velocity: np.ndarray,
    mass: float,
    friction: float,
) -> int:
    """Create the cube's rigid body, already moving with the belt."""
    half = [draw.size_m / 2] * 3
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = p.createVisualShape(
        p.GEOM_BOX, halfExtents=half, rgbaColor=[*draw.rgb, 1.0], physicsClientId=client
    )
    quat = p.getQuaternionFromEuler((0.0, 0.0, belt_yaw + math.radians(draw.yaw_deg)))
    body = p.createMultiBody(mass, col, vis, position.tolist(), quat, physicsClientId=client)
    p.changeDynamics(
        body,
        -1,
        lateralFriction=friction,
        linearDamping=0.0,
        angularDamping=0.0,
        physicsClientId=client,
    )
    p.resetBaseVelocity(body, velocity.tolist(), (0.0, 0.0, 0.0), physicsClientId=client)
    return body
