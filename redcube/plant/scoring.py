"""Ground-truth scoring: follows every live cube each step and gives it an outcome.

- grasp: both fingers touch the cube and it is off the belt (no slat contact, centre at
  least LIFT_MARGIN_M above its resting height); the grasp error is the TCP-to-centre
  distance at the first tick of that two-finger contact;
- release: a held cube has lost two-finger contact for RELEASE_TICKS consecutive ticks
  (the release time is the first of them);
- final outcome, when the cube has come to rest (speed below REST_SPEED_MPS for REST_TICKS)
  off the belt: `binned` inside the container, else `dropped` if it was ever lifted, else
  `missed`; a cube that falls below KILL_Z_M is finished the same way. A lifted cube that
  lands back on the belt is live again and may be picked again.
Cubes that end outside the container are removed from the simulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from redcube.plant.arm import Arm
from redcube.plant.belt import Belt
from redcube.plant.config import ContainerConfig
from redcube.plant.cubes import CubeRecord

LIFT_MARGIN_M = 0.003
RELEASE_TICKS = 10
REST_SPEED_MPS = 0.005
REST_ANGULAR_RADPS = 0.05
REST_TICKS = 200
KILL_Z_M = -0.5

Vec3 = tuple[float, float, float]


@dataclass
class _Live:
    record: CubeRecord
    body: int
    rest_z: float
    lifted: bool = False
    held: bool = False
    touch_error_mm: float | None = None
    lost_ticks: int = 0
    lost_since_s: float = 0.0
    still_ticks: int = 0


class Container:
    """The container's inside volume, for the 'binned' test."""

    def __init__(self, cfg: ContainerConfig) -> None:
        self.cfg = cfg
        self.origin = np.array(cfg.pose.xyz)
        self.rotation = cfg.pose.rotation()

    def contains(self, xyz: np.ndarray) -> bool:
        """Whether a point lies inside the box (between the walls, below their top)."""
        local = self.rotation.T @ (np.asarray(xyz) - self.origin)
        hx, hy = self.cfg.inner_size[0] / 2, self.cfg.inner_size[1] / 2
        return (
            abs(local[0]) <= hx
            and abs(local[1]) <= hy
            and 0.0 <= local[2] <= (self.cfg.wall_height)
        )


class Scorer:
    """Per-step bookkeeping of every cube still without a final outcome."""

    def __init__(self, client: int, arm: Arm, belt: Belt, container: Container, dt: float) -> None:
        self.client = client
        self.arm = arm
        self.belt = belt
        self.container = container
        self.dt = dt
        self.live: dict[int, _Live] = {}
        self.binned_bodies: dict[int, int] = {}

    def add(self, record: CubeRecord, body: int) -> None:
        """Start following a newly spawned cube."""
        self.live[record.id] = _Live(record, body, self.belt.top + record.size_m / 2)

    def body_of(self, cube_id: int) -> int | None:
        """The PyBullet body of a live or binned (kept) cube; None once it was removed."""
        item = self.live.get(cube_id)
        return item.body if item else self.binned_bodies.get(cube_id)

    def update(self, time_s: float) -> None:
        """Advance every live cube's grasp/release/rest state by one step."""
        touching = self._arm_contacts()
        tcp: np.ndarray | None = None
        for item in list(self.live.values()):
            pos = p.getBasePositionAndOrientation(item.body, physicsClientId=self.client)[0]
            left, right, robot = touching.get(item.body, (False, False, False))
            if left and right:
                if item.touch_error_mm is None:
                    tcp = self.arm.tcp_pose()[0] if tcp is None else tcp
                    item.touch_error_mm = float(np.linalg.norm(tcp - np.array(pos)) * 1000.0)
                self._holding(item, pos, self._touches_belt(item.body), time_s)
            else:
                self._not_holding(item, time_s)
            self._check_rest(item, pos, robot, time_s)

    def _arm_contacts(self) -> dict[int, tuple[bool, bool, bool]]:
        """For each body the arm touches: (left finger, right finger, any arm link)."""
        out: dict[int, tuple[bool, bool, bool]] = {}
        fl, fr = self.arm.fingers
        for c in p.getContactPoints(bodyA=self.arm.body, physicsClientId=self.client):
            other, link = c[2], c[3]
            left, right, _ = out.get(other, (False, False, True))
            out[other] = (left or link == fl, right or link == fr, True)
        return out

    def _touches_belt(self, body: int) -> bool:
        carriers = self.belt.bodies
        return any(
            c[2] in carriers for c in p.getContactPoints(bodyA=body, physicsClientId=self.client)
        )

    def _holding(self, item: _Live, pos: Vec3, on_belt: bool, time_s: float) -> None:
        item.lost_ticks = 0
        if item.held or on_belt or pos[2] < item.rest_z + LIFT_MARGIN_M:
            return
        item.held = item.lifted = True
        rec = item.record
        if rec.grasp_s is None:
            rec.grasp_s = time_s
            rec.grasp_error_mm = item.touch_error_mm

    def _not_holding(self, item: _Live, time_s: float) -> None:
        if not item.held:
            item.touch_error_mm = None
            return
        if item.lost_ticks == 0:
            item.lost_since_s = time_s
        item.lost_ticks += 1
        if item.lost_ticks >= RELEASE_TICKS:
            item.held = False
            item.touch_error_mm = None
            item.record.release_s = item.lost_since_s

    def _check_rest(self, item: _Live, pos: Vec3, robot: bool, time_s: float) -> None:
        if pos[2] < KILL_Z_M:
            self._finish(item, "dropped" if item.lifted else "missed", time_s)
            return
        if robot or item.held or self._on_belt(pos):
            item.still_ticks = 0
            return
        lin, ang = p.getBaseVelocity(item.body, physicsClientId=self.client)
        still = math.hypot(*lin) < REST_SPEED_MPS and math.hypot(*ang) < REST_ANGULAR_RADPS
        item.still_ticks = item.still_ticks + 1 if still else 0
        if item.still_ticks < REST_TICKS:
            return
        if self.container.contains(np.array(pos)):
            self._finish(item, "binned", time_s)
        else:
            self._finish(item, "dropped" if item.lifted else "missed", time_s)

    def _on_belt(self, pos: Vec3) -> bool:
        return pos[2] >= self.belt.top - 0.005 and self.belt.over(pos)

    def _finish(self, item: _Live, outcome: str, time_s: float) -> None:
        rec = item.record
        rec.outcome, rec.final, rec.end_s = outcome, True, time_s
        del self.live[rec.id]
        if outcome == "binned":
            self.binned_bodies[rec.id] = item.body
        else:
            p.removeBody(item.body, physicsClientId=self.client)

    def stop(self, time_s: float) -> None:
        """The time cap: give every live cube the outcome of where it is now."""
        for item in list(self.live.values()):
            pos = p.getBasePositionAndOrientation(item.body, physicsClientId=self.client)[0]
            if item.held:
                outcome = "held"
            elif self.container.contains(np.array(pos)):
                outcome = "binned"
            elif self._on_belt(pos):
                outcome = "on_belt"
            else:
                outcome = "dropped" if item.lifted else "missed"
            self._finish(item, outcome, time_s)
