"""The conveyor: a speed schedule drawn from the scenario, what carries the cubes, and the
slats the camera sees.

What carries the cubes (`belt.carrier`). Setting a cube's velocity each step while friction
acts makes it run slow (about mu·g·dt lost per step), and zeroing its friction loses the
grip: the belt must carry the cubes through ordinary friction, as a real one does.
- `box` (the default): one mass-0 collision box the size of the belt, given the belt's
  velocity and put back in place after every step. The contact solver sees a surface moving
  at the belt's speed; PyBullet's integration of the box's position is undone each step
  (putting it back also zeroes its velocity, so the velocity is given again). One body and
  two or three PyBullet calls a step, whatever the speed profile.
- `slats`: a ring of mass-0 slats, each given the belt velocity and moved back to the start
  when it passes the end (PyBullet integrates their positions). Every speed change costs a
  call per slat, and a cube rests on one or two slats (one or two contact manifolds).
Both carry a cube at the belt's speed within a few µm/s (figures in docs/plant.md).

What the camera sees is the slats either way: a ring of boxes of two shades moving at the
belt's speed. With the box carrier they are drawn only (no collision shape), and placed
where the ring is (`sync_slats`) just before anything draws them. Their layout is a
function of `travel` alone, which is what lets the camera composite the belt's image
(redcube/plant/compositing.py).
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
SLOTS_PER_BODY = 16
"""PyBullet takes at most 16 shapes in one visual shape array."""
SLAT_PHASE_M = 2.3e-5
"""Where the ring starts: slat i's centre is (i + 1/2) pitches plus this from the belt's
start, at zero travel. With 0, the default camera has a slat edge exactly on its centre row
at every pitch of travel, and the composited camera must render such frames whole (see
compositing.py): at a constant 0.05 m/s, one frame in 25. With this phase, the shipped
constant speeds and 0.06 and 0.08 m/s put no edge within its tie distance of a row of the
default camera at 640×480 or 320×240 in any frame (1 000 frames checked; 24 with 0)."""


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
    """The belt in one physics client; `travel` is the distance it has moved (m).

    `bodies` are the bodies that carry cubes (for contact tests); `slats` are the bodies
    the camera sees, in ring order (slat i has shade `SLAT_COLORS[i % 2]`).
    """

    def __init__(self, client: int, cfg: BeltConfig, follow_slats: bool = False) -> None:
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
        self._offsets = (np.arange(self.count) + 0.5) * self.pitch + SLAT_PHASE_M
        self._u = self._offsets.copy()
        self._synced_travel: float | None = 0.0
        self.travel = 0.0
        self.speed = 0.0
        self.carrier = cfg.carrier
        self.follow_slats = follow_slats
        """Place the drawn slats after every step (a GUI window shows the belt moving)."""
        if cfg.carrier == "slats":
            self.slats = [self._make_slat(i) for i in range(self.count)]
            self.bodies = frozenset(self.slats)
            self._shades: list[int | None] = []
        else:
            self.slats = self._make_drawn_ring()
            self._shades = [i % 2 for i in range(self.count)]  # slot j's shade now
            self.box = self._make_box()
            self._box_place = [float(v) for v in np.array(cfg.pose.xyz) - [0, 0, self._half_t]]
            self.bodies = frozenset((self.box,))

    @property
    def _half_t(self) -> float:
        return self.cfg.slat_thickness / 2

    def _make_slat(self, i: int) -> int:
        half = (self.pitch / 2, self.cfg.width / 2, self._half_t)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=SLAT_COLORS[i % 2], physicsClientId=self.client
        )
        body = p.createMultiBody(
            0.0, col, vis, self._slat_position(self._u[i]), self._quat, physicsClientId=self.client
        )
        p.changeDynamics(body, -1, lateralFriction=self.cfg.friction, physicsClientId=self.client)
        return body

    def _make_drawn_ring(self) -> list[int]:
        """The slats to draw, as slots of visual shapes (no collision shape) side by side,
        SLOTS_PER_BODY to a body: slot j holds the j-th slat from the belt's start. Each body
        costs the physics step about what one box does; a body per slat cost 5 µs a step."""
        half = [self.pitch / 2, self.cfg.width / 2, self._half_t]
        bodies = []
        for first in range(0, self.count, SLOTS_PER_BODY):
            n = min(SLOTS_PER_BODY, self.count - first)
            vis = p.createVisualShapeArray(
                [p.GEOM_BOX] * n,
                halfExtents=[half] * n,
                rgbaColors=[list(SLAT_COLORS[(first + k) % 2]) for k in range(n)],
                visualFramePositions=[[k * self.pitch, 0.0, 0.0] for k in range(n)],
                physicsClientId=self.client,
            )
            place = self._slat_position(self._offsets[first])
            bodies.append(
                p.createMultiBody(0.0, -1, vis, place, self._quat, physicsClientId=self.client)
            )
        return bodies

    def _make_box(self) -> int:
        half = (self.cfg.length / 2, self.cfg.width / 2, self._half_t)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        centre = np.array(self.cfg.pose.xyz) - [0.0, 0.0, self._half_t]
        body = p.createMultiBody(
            0.0, col, -1, centre.tolist(), self._quat, physicsClientId=self.client
        )
        p.changeDynamics(body, -1, lateralFriction=self.cfg.friction, physicsClientId=self.client)
        # PyBullet draws a body without a visual shape by its collision shape: not this one
        p.changeVisualShape(body, -1, rgbaColor=(1.0, 1.0, 1.0, 0.0), physicsClientId=self.client)
        return body

    def _slat_position(self, u: float) -> list[float]:
        centre = self.start + self.direction * u
        return [float(centre[0]), float(centre[1]), self.top - self._half_t]

    def set_speed(self, speed: float) -> None:
        """Give the carrier the belt velocity (only when it changed: bodies keep it)."""
        if speed == self.speed:
            return
        self.speed = speed
        vel = (self.direction * speed).tolist()
        for body in self.bodies:
            p.resetBaseVelocity(body, vel, (0.0, 0.0, 0.0), physicsClientId=self.client)

    def advance(self, dt: float, next_speed: float | None = None) -> None:
        """Account for one step of travel: put the box back, or move slats that passed the
        end back to the start; then take `next_speed` (if given) for the coming step."""
        self.travel += self.speed * dt
        if self.carrier == "box":  # putting the box back also stops it: give it its speed
            if next_speed is not None:
                self.speed = next_speed
            p.resetBasePositionAndOrientation(
                self.box, self._box_place, self._quat, physicsClientId=self.client
            )
            vel = [self._dx * self.speed, self._dy * self.speed, 0.0]
            p.resetBaseVelocity(self.box, vel, (0.0, 0.0, 0.0), physicsClientId=self.client)
            if self.follow_slats:
                self.sync_slats()
            return
        u = (self._offsets + self.travel) % self.cfg.length
        wrapped = np.nonzero(u < self._u)[0]
        self._u = u
        for i in wrapped:
            p.resetBasePositionAndOrientation(
                self.slats[i], self._slat_position(u[i]), self._quat, physicsClientId=self.client
            )
            vel = (self.direction * self.speed).tolist()
            p.resetBaseVelocity(self.slats[i], vel, (0.0, 0.0, 0.0), physicsClientId=self.client)
        if next_speed is not None:
            self.set_speed(next_speed)

    def slat_offsets(self) -> np.ndarray:
        """Each slat's centre as distance from the belt's start (m), in ring order: where the
        slats are now (the physical ones) or are drawn (see `sync_slats`)."""
        if self.carrier == "slats":
            return self._u
        return (self._offsets + self.travel) % self.cfg.length

    def sync_slats(self) -> None:
        """Put the drawn slats where the ring is now, in their shades (the box carrier
        only: physical slats are always in place). Nothing to do when nothing moved."""
        if self.carrier == "slats" or self._synced_travel == self.travel:
            return
        offsets = self.slat_offsets()
        order = np.argsort(offsets)
        for b, body in enumerate(self.slats):
            first = b * SLOTS_PER_BODY
            p.resetBasePositionAndOrientation(
                body,
                self._slat_position(offsets[order[first]]),
                self._quat,
                physicsClientId=self.client,
            )
        for j, ring_index in enumerate(order.tolist()):
            shade = ring_index % 2
            if self._shades[j] != shade:
                body, k = self.slats[j // SLOTS_PER_BODY], j % SLOTS_PER_BODY
                p.changeVisualShape(
                    body,
                    -1,
                    shapeIndex=k,
                    rgbaColor=SLAT_COLORS[shade],
                    physicsClientId=self.client,
                )
                self._shades[j] = shade
        self._synced_travel = self.travel

    def drawn_visuals(self) -> list[tuple[int, int, int, tuple[float, ...]]]:
        """Every drawn slat as (body, link, shape index, colour): what to hide while only
        the foreground is rendered, and how to show it again."""
        if self.carrier == "slats":
            return [(body, -1, -1, SLAT_COLORS[i % 2]) for i, body in enumerate(self.slats)]
        return [
            (self.slats[j // SLOTS_PER_BODY], -1, j % SLOTS_PER_BODY, SLAT_COLORS[shade])
            for j, shade in enumerate(self._shades)
        ]

    def drawn_slats(self) -> list[tuple[np.ndarray, int]]:
        """Where PyBullet draws each slat (centre in frame 0) and its shade (0 or 1), from
        the start of the belt on: what a whole render shows (for tests)."""
        out = []
        if self.carrier == "slats":
            for i, body in enumerate(self.slats):
                pos = p.getBasePositionAndOrientation(body, physicsClientId=self.client)[0]
                out.append((np.array(pos), i % 2))
        else:
            for b, body in enumerate(self.slats):
                pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
                shapes = p.getVisualShapeData(body, physicsClientId=self.client)
                for k, shape in enumerate(shapes):
                    centre = p.multiplyTransforms(pos, orn, shape[5], (0, 0, 0, 1))[0]
                    # the shade as set (PyBullet reports one colour for all of a body's shapes)
                    out.append((np.array(centre), self._shades[b * SLOTS_PER_BODY + k]))
        return sorted(out, key=lambda item: self.along(item[0]))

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
