"""The physics client and the static parts of the cell: floor and container.

Solver settings (measured on the project's 2-core machine; see docs/plant.md):
- fixed step 1 ms: at 1/240 s small cubes rock on a moving belt; at 1 ms they do not,
  and it is the effector's own period, so one command is one physics step;
- 50 solver iterations (PyBullet's default): the figures for fewer iterations are in
  docs/plant.md and PHYSICS_NOTES below; the grasp and the arm's tracking were checked at
  this setting, and the step stays well under a millisecond;
- deterministic overlapping pairs, so contact order (hence results) does not depend on
  the order bodies were created and removed in.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from redcube.plant.config import ContainerConfig, PhysicsConfig

DT_S = 0.001
FLOOR_FRICTION = 0.6
CONTAINER_RGBA = (0.55, 0.42, 0.28, 1.0)
FLOOR_RGBA = (0.80, 0.80, 0.78, 1.0)


def connect(gui: bool) -> int:
    """A private physics client: headless unless asked for a window."""
    client = p.connect(p.GUI if gui else p.DIRECT)
    if client < 0:
        raise RuntimeError("could not start a PyBullet physics client")
    return client


def configure(client: int, cfg: PhysicsConfig) -> None:
    """Gravity, the fixed 1 ms step and the solver settings documented above."""
    p.resetSimulation(physicsClientId=client)
    p.setGravity(0.0, 0.0, cfg.gravity, physicsClientId=client)
    p.setPhysicsEngineParameter(
        fixedTimeStep=DT_S,
        numSubSteps=0,
        numSolverIterations=cfg.solver_iterations,
        deterministicOverlappingPairs=1,
        physicsClientId=client,
    )


def add_floor(client: int) -> int:
    """A floor plane at z = 0 that stops fallen cubes but is transparent to the camera:
    drawn, it makes a 640x480 frame cost 76 ms instead of 13 ms (measured, empty scene).
    The side view shows it (see `show_floor`)."""
    shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    body = p.createMultiBody(0.0, shape, -1, (0.0, 0.0, 0.0), physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=FLOOR_FRICTION, physicsClientId=client)
    show_floor(client, body, False)
    return body


def show_floor(client: int, floor: int, visible: bool) -> None:
    """Make the floor visible (for the side view) or transparent (for the camera)."""
    rgba = FLOOR_RGBA if visible else (1.0, 1.0, 1.0, 0.0)
    p.changeVisualShape(floor, -1, rgbaColor=rgba, physicsClientId=client)


def add_container(client: int, cfg: ContainerConfig) -> int:
    """The open box: a bottom and four walls around the inner size, as one static body."""
    ix, iy = cfg.inner_size
    t, h = cfg.wall_thickness, cfg.wall_height
    parts = [
        ((ix / 2 + t, iy / 2 + t, t / 2), (0.0, 0.0, -t / 2)),
        ((t / 2, iy / 2 + t, h / 2), (ix / 2 + t / 2, 0.0, h / 2)),
        ((t / 2, iy / 2 + t, h / 2), (-ix / 2 - t / 2, 0.0, h / 2)),
        ((ix / 2, t / 2, h / 2), (0.0, iy / 2 + t / 2, h / 2)),
        ((ix / 2, t / 2, h / 2), (0.0, -iy / 2 - t / 2, h / 2)),
    ]
    halves = [list(hx) for hx, _ in parts]
    offsets = [list(o) for _, o in parts]
    col = p.createCollisionShapeArray(
        [p.GEOM_BOX] * 5, halfExtents=halves, collisionFramePositions=offsets,
        physicsClientId=client,
    )
    vis = p.createVisualShapeArray(
        [p.GEOM_BOX] * 5, halfExtents=halves, visualFramePositions=offsets,
        rgbaColors=[list(CONTAINER_RGBA)] * 5, physicsClientId=client,
    )
    quat = p.getQuaternionFromEuler(cfg.pose.rpy)
    body = p.createMultiBody(0.0, col, vis, list(cfg.pose.xyz), quat, physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=FLOOR_FRICTION, physicsClientId=client)
    return body


def container_centre_top(cfg: ContainerConfig) -> np.ndarray:
    """The centre of the container's opening (a convenient release point is above it)."""
    return np.array(cfg.pose.xyz) + cfg.pose.rotation() @ np.array([0.0, 0.0, cfg.wall_height])
