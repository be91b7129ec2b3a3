"""The conveyor: a speed schedule drawn from the scenario, and a ring of moving slats.

Why slats: setting a cube's velocity each step while friction acts makes it run slow
(about mu·g·dt lost per step), and zeroing its friction loses the grip. A ring of mass-0
slats, each given the belt velocity and moved back to the start when it passes the end,
carries whatever sits on it at exactly the belt speed through ordinary friction (the
measured cube speed error is in docs/plant.md). PyBullet integrates the position of a
mass-0 body that has a velocity, so a slat only needs a new velocity when the speed
changes, and a new position when it wraps around.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pybullet as p

from redcube.plant.config import BeltConfig
from redcube.plant.scenario import SpeedProfile

SLAT_COLORS = ((0.20, 0.21, 0.23, 1.0), (0.25, 0.26, 0.28, 1.0))
"""Two dark shades, alternating, so the belt's motion shows in a video."""


class BeltSpeed:
    """The commanded belt speed (m/s) over time, advanced one step at a time.

    The profile gives a raw target; the belt follows it no faster than the drive's
    acceleration limit. All randomness comes from the generator passed in.
    """

    def __init__(self, profile: SpeedProfile, rng: np.random.Generator) -> None:
        self.profile = profile
        self.rng = rng
        self.period = profile.period()
        self._knot_index = -1
        self._knots: tuple[float, float] = (0.0, 0.0)
        self.t = 0.0
        self.value = self._target(0.0)

    def advance(self, dt: float) -> float:
        """Move time on by dt and return the speed for the step that starts then."""
        self.t += dt
        target = self._target(self.t)
        limit = self.profile.accel_mps2 * dt
        self.value += min(max(target - self.value, -limit), limit)
        return self.value

    def _target(self, t: float) -> float:
        prof = self.profile
        if prof.profile == "constant":
            assert prof.value is not None
            return prof.value
        if prof.profile == "sine":
            mid, amp = (prof.min + prof.max) / 2, (prof.max - prof.min) / 2
            return mid + amp * math.sin(2 * math.pi * t / self.period)
        index = int(t // self.period)
        while self._knot_index < index:
            self._next_knot()
        if prof.profile == "steps":
            return self._knots[0]
        frac = t / self.period - index
        return self._knots[0] + (self._knots[1] - self._knots[0]) * frac

    def _next_knot(self) -> None:
        prof = self.profile
        if self._knot_index < 0:
            first = float(self.rng.uniform(prof.min, prof.max))
            self._knots = (first, self._draw_after(first))
        else:
            self._knots = (self._knots[1], self._draw_after(self._knots[1]))
        self._knot_index += 1

    def _draw_after(self, previous: float) -> float:
        prof = self.profile
        if prof.profile == "steps":
            return float(self.rng.uniform(prof.min, prof.max))
        value = previous + float(self.rng.normal(0.0, prof.step_mps))
        return _reflect(value, prof.min, prof.max)


def _reflect(value: float, lo: float, hi: float) -> float:
    """Fold a value back into [lo, hi] as a mirror would (lo == hi gives lo)."""
    span = hi - lo
    if span <= 0:
        return lo
    folded = (value - lo) % (2 * span)
    return lo + (folded if folded <= span else 2 * span - folded)


class Belt:
    """The slat ring in one physics client; `travel` is the distance the belt has moved."""

    def __init__(self, client: int, cfg: BeltConfig) -> None:
        self.client = client
        self.cfg = cfg
        self.count = max(2, round(cfg.length / cfg.slat_pitch))
        self.pitch = cfg.length / self.count
        yaw = cfg.pose.rpy[2]
        self.direction = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        self.start = np.array(cfg.pose.xyz) - self.direction * cfg.length / 2
        self.top = cfg.pose.xyz[2]
        self._sx, self._sy = float(self.start[0]), float(self.start[1])
        self._dx, self._dy = float(self.direction[0]), float(self.direction[1])
        self._quat = p.getQuaternionFromEuler((0.0, 0.0, yaw))
        self._offsets = (np.arange(self.count) + 0.5) * self.pitch
        self._u = self._offsets.copy()
        self.travel = 0.0
        self.speed = 0.0
        self.slats = [self._make_slat(i) for i in range(self.count)]
        self.slat_set = frozenset(self.slats)

    def _make_slat(self, i: int) -> int:
        half = (self.pitch / 2, self.cfg.width / 2, self.cfg.slat_thickness / 2)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=SLAT_COLORS[i % 2], physicsClientId=self.client
        )
        body = p.createMultiBody(
            0.0, col, vis, self._slat_position(self._u[i]), self._quat, physicsClientId=self.client
        )
        p.changeDynamics(body, -1, lateralFriction=self.cfg.friction, physicsClientId=self.client)
        return body

    def _slat_position(self, u: float) -> list[float]:
        centre = self.start + self.direction * u
        return [float(centre[0]), float(centre[1]), self.top - self.cfg.slat_thickness / 2]

    def set_speed(self, speed: float) -> None:
        """Give every slat the belt velocity (only when it changed: slats keep it)."""
        if speed == self.speed:
            return
        self.speed = speed
        vel = (self.direction * speed).tolist()
        for body in self.slats:
            p.resetBaseVelocity(body, vel, (0.0, 0.0, 0.0), physicsClientId=self.client)

    def advance(self, dt: float) -> None:
        """Account for one step of travel; move slats that passed the end back to the start."""
        self.travel += self.speed * dt
        u = (self._offsets + self.travel) % self.cfg.length
        wrapped = np.nonzero(u < self._u)[0]
        self._u = u
        for i in wrapped:
            p.resetBasePositionAndOrientation(
                self.slats[i], self._slat_position(u[i]), self._quat, physicsClientId=self.client
            )
            vel = (self.direction * self.speed).tolist()
            p.resetBaseVelocity(self.slats[i], vel, (0.0, 0.0, 0.0), physicsClientId=self.client)

    def along(self, xyz: Sequence[float]) -> float:
        """Distance of a point from the belt's start, measured along the direction of travel."""
        return (xyz[0] - self._sx) * self._dx + (xyz[1] - self._sy) * self._dy

    def across(self, xyz: Sequence[float]) -> float:
        """Signed lateral offset of a point from the belt's centre line (left of travel > 0)."""
        return -(xyz[0] - self._sx) * self._dy + (xyz[1] - self._sy) * self._dx

    def over(self, xyz: Sequence[float], margin: float = 0.0) -> bool:
        """Whether a point lies within the belt's footprint (grown by `margin`)."""
        a = self.along(xyz)
        return -margin <= a <= self.cfg.length + margin and abs(self.across(xyz)) <= (
            self.cfg.width / 2 + margin
        )
