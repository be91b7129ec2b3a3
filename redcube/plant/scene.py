"""The physics client and the static parts of the cell: floor and container.

Solver settings, with the measurements behind them (2-core machine, CPU time; the
scripted pick of tests/plant/test_grasp.py, 1 m/s transport, 20 N fingers):
- fixed step 1 ms: the effector's own period, so one command is one physics step; at
  this step a cube on the belt keeps its speed within 0.03 mm/s and its height within
  0.4 µm through speed changes (tests/plant/test_belt.py);
- 50 solver iterations (PyBullet's default). Step cost hardly depends on it (0.224 ms at
  5 iterations, 0.236 ms at 50 and at 100), but grip does: at 5 a 0.03 m cube was lost in
  transport; at 10 it slipped 5.9 mm in the hand and the fingers sank 0.5 mm into it; at
  20 a 0.06 m cube slipped 2.8 mm; at 50 the slip was 0.24 mm (0.03 m) and 0.79 mm
  (0.06 m) with under 0.07 mm of sinking, no better at 100;
- no sub-steps, and deterministic overlapping pairs so that contact order (hence the
  result) does not depend on the order bodies were created and removed in.
"""

from __future__ import annotations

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
