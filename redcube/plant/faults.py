"""The faults of the world: injected into the cell from the scenario's `faults` section.

Every fault's time and size is drawn when the cell is built, from the fault generator the
cell derives from the run's seed (one stream per kind, so adding or removing a kind changes
no other kind's faults, and no fault changes the cube sequence or the belt's speed profile).
What each kind does:

- `camera_blackout`: for its duration every frame is black (all zeros: a camera whose light
  or lens is gone still delivers frames; a lost frame is `camera.dropout`'s);
- `frame_freeze`: for its duration the camera delivers the last frame it delivered, byte
  for byte (as a stalled camera whose driver sends its last buffer again);
- `gripper_slip`: the first cube held (lifted off the belt by both fingers) at or after the
  fault's time, once it has been held for `after_s`, passes through the fingers and falls
  where physics takes it: the cube's collisions with the arm are off until it is clear of
  every link of the arm (3 mm), then on again;
- `belt_stop`: the belt stops dead for the duration, then runs on at its profile's speed
  (the profile runs on meanwhile; cubes are spawned by belt travel, so none is spawned while
  it stands);
- `belt_jerk`: the belt's speed changes at once by the drawn amount for the duration, kept
  between 0 and the highest speed a scenario may ask for (a stop wins over a jerk);
- `cube_knock`: at the fault's time (or the first moment after it when a cube rides the
  belt untouched by the arm) one of the cubes on the belt, chosen at random, is given a
  sideways velocity that slides it the drawn distance against the belt's friction, toward
  the drawn side; never off the belt: the distance is cut to leave the cube KNOCK_MARGIN_M
  from the belt's edge, and the other side is taken when the drawn one has no room.

`summary()` lists, per kind given, every fault injected with its time and what it did.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pybullet as p

from redcube.plant.scenario import FAULT_KINDS, JERK_LIMIT_MPS, FaultsSpec

KNOCK_MARGIN_M = 0.01
"""How close to the belt's edge a knock may push a cube (its corner, at any yaw)."""
CLEAR_M = 0.003
"""A slipped cube's collisions with the arm are on again once it is this far from it."""
LASTING = ("camera_blackout", "frame_freeze", "belt_stop", "belt_jerk")


@dataclass
class FaultEvent:
    """One fault: when it is due, its drawn sizes, and what happened when it was injected."""

    kind: str
    due_s: float
    duration_s: float = 0.0
    value: float = 0.0
    """The jerk's speed change (m/s), the slip's hold time (s), the knock's distance (m)."""
    draws: tuple[float, float] = (0.0, 0.0)
    """Two uniform numbers for choices made when it is injected (a knock's cube and side)."""
    injected_s: float | None = None
    detail: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"t_s": round(self.injected_s or self.due_s, 3)}
        if self.kind in LASTING:
            out["duration_s"] = round(self.duration_s, 3)
        if self.kind == "belt_jerk":
            out["speed_change_mps"] = round(self.value, 4)
        if self.kind != "belt_jerk" and self.kind not in LASTING:
            out["due_s"] = round(self.due_s, 3)
        out.update(self.detail)
        return out


def draw_events(spec: FaultsSpec, rng: np.random.Generator, window_s: float) -> list[FaultEvent]:
    """Every fault of the run, by kind then time: each kind from its own child stream."""
    streams = dict(zip(FAULT_KINDS, rng.spawn(len(FAULT_KINDS)), strict=True))
    events: list[FaultEvent] = []
    for name, kind in spec.kinds():
        events += _draw_kind(name, kind, streams[name], window_s)
    return events


def _draw_kind(name: str, kind: Any, rng: np.random.Generator, window_s: float) -> list:
    if kind.at is not None:
        times = sorted(kind.at)
    else:
        assert kind.rate_per_min is not None
        times, t = [], 0.0
        while True:
            t += float(rng.exponential(60.0 / kind.rate_per_min))
            if t >= window_s:
                break
            times.append(t)
    out = []
    for t in times:  # each event's sizes drawn in a fixed order, right after its time
        ranges = kind.ranges()
        duration = ranges.get("duration_s", (0.0, 0.0))
        size = next((r for k, r in ranges.items() if k != "duration_s"), (0.0, 0.0))
        event = FaultEvent(
            name,
            float(t),
            float(rng.uniform(*duration)),
            float(rng.uniform(*size)),
            (float(rng.random()), float(rng.random())),
        )
        out.append(event)
    return out


class FaultInjector:
    """Injects the scenario's faults into one cell: `step` once a tick (after physics, before
    the belt moves), `belt_speed` and `frame` on the belt's and the camera's paths."""

    def __init__(
        self,
        spec: FaultsSpec,
        window_s: float,
        rng: np.random.Generator,
        client: int,
        arms: Sequence[Any],
        belt: Any,
        scorer: Any,
        gravity: float = 9.81,
    ) -> None:
        self.spec = spec
        self.client = client
        self.arm_bodies = [arm.body for arm in arms]
        self.belt = belt
        self.scorer = scorer
        self.gravity = abs(gravity)
        self.events = draw_events(spec, rng, window_s)
        self._pending = sorted(self.events, key=lambda e: (e.due_s, FAULT_KINDS.index(e.kind)))
        self._active: list[FaultEvent] = []
        self._armed: list[FaultEvent] = []  # due slips and knocks waiting for their cube
        self._held_since: dict[int, float] = {}
        self._slipping: dict[int, int] = {}  # cube body -> cube id, collisions with arm off
        self._last_frames: dict[Any, np.ndarray] = {}
        self._arm_links = {
            body: list(range(-1, p.getNumJoints(body, physicsClientId=client)))
            for body in self.arm_bodies
        }
        self.idle = not self.events

    # -- each tick ------------------------------------------------------------------------

    def step(self, time_s: float) -> None:
        """Start the faults now due, end those over, fire slips and knocks whose cube is
        there, and turn a slipped cube's collisions back on once it is clear of the arm."""
        if self.idle:
            return
        while self._pending and self._pending[0].due_s <= time_s:
            event = self._pending.pop(0)
            if event.kind in LASTING:
                event.injected_s = event.due_s
                self._active.append(event)
            else:
                self._armed.append(event)
        if self._active:
            self._active = [e for e in self._active if time_s < e.due_s + e.duration_s]
        if self._armed or self._slipping:
            self._track_holds(time_s)
        for event in list(self._armed):
            fired = self._slip(event, time_s) if event.kind == "gripper_slip" else self._knock(
                event, time_s
            )
            if fired:
                event.injected_s = time_s
                self._armed.remove(event)
        if self._slipping:
            self._restore_collisions()
        self.idle = not (self._pending or self._active or self._armed or self._slipping)

    def _active_kind(self, kind: str) -> FaultEvent | None:
        for event in self._active:
            if event.kind == kind:
                return event
        return None

    def _track_holds(self, time_s: float) -> None:
        held = {cid for cid, item in self.scorer.live.items() if item.held}
        for cid in list(self._held_since):
            if cid not in held:
                del self._held_since[cid]
        for cid in held:
            self._held_since.setdefault(cid, time_s)

    def _slip(self, event: FaultEvent, time_s: float) -> bool:
        for cid, since in sorted(self._held_since.items()):
            item = self.scorer.live.get(cid)
            if item is None or item.body in self._slipping or time_s - since < event.value:
                continue
            self._collide(item.body, False)
            self._slipping[item.body] = cid
            pos = p.getBasePositionAndOrientation(item.body, physicsClientId=self.client)[0]
            event.detail = {
                "cube": cid,
                "held_s": round(time_s - since, 3),
                "at_xyz": [round(float(v), 3) for v in pos],
            }
            return True
        return False

    def _collide(self, body: int, on: bool) -> None:
        """Turn a cube's collisions with every link of every arm on or off."""
        for arm, links in self._arm_links.items():
            for link in links:
                p.setCollisionFilterPair(body, arm, -1, link, int(on), physicsClientId=self.client)

    def _restore_collisions(self) -> None:
        for body, cid in list(self._slipping.items()):
            alive = self.scorer.body_of(cid) == body  # a cube that ended off the bin is gone
            if alive:
                if any(
                    p.getClosestPoints(body, arm, CLEAR_M, physicsClientId=self.client)
                    for arm in self.arm_bodies
                ):
                    continue
                self._collide(body, True)
            del self._slipping[body]

    def _knock(self, event: FaultEvent, time_s: float) -> bool:
        belt = self.belt
        candidates = []
        for cid, item in sorted(self.scorer.live.items()):
            if item.held or item.body in self._slipping:
                continue
            pos = p.getBasePositionAndOrientation(item.body, physicsClientId=self.client)[0]
            if abs(pos[2] - item.rest_z) > 0.005 or not belt.over(pos):
                continue
            if any(
                p.getContactPoints(bodyA=item.body, bodyB=arm, physicsClientId=self.client)
                for arm in self.arm_bodies
            ):
                continue
            candidates.append((cid, item, pos))
        if not candidates:
            return False
        cid, item, pos = candidates[min(int(event.draws[0] * len(candidates)), len(candidates) - 1)]
        across = belt.across(pos)
        room = belt.cfg.width / 2 - item.record.size_m * 0.7072 - KNOCK_MARGIN_M
        rooms = {1: max(0.0, room - across), -1: max(0.0, room + across)}
        side = 1 if event.draws[1] < 0.5 else -1
        if rooms[side] < min(event.value, rooms[-side]):
            side = -side
        distance = min(event.value, rooms[side])
        mu = (
            p.getDynamicsInfo(item.body, -1, physicsClientId=self.client)[1]
            * belt.cfg.friction
        )
        speed = math.sqrt(2.0 * mu * self.gravity * distance)
        left = np.array([-belt.direction[1], belt.direction[0], 0.0])
        lin, ang = p.getBaseVelocity(item.body, physicsClientId=self.client)
        push = np.array(lin) + left * side * speed
        p.resetBaseVelocity(item.body, push.tolist(), ang, physicsClientId=self.client)
        event.detail = {
            "cube": cid,
            "distance_m": round(distance, 4),
            "side": "left" if side > 0 else "right",
            "across_m": round(float(across), 4),
        }
        return True

    # -- on the belt's and the camera's paths -----------------------------------------------

    def belt_speed(self, speed: float) -> float:
        """The belt's speed for the coming step, given its profile's."""
        if self.idle or not self._active:
            return speed
        if self._active_kind("belt_stop") is not None:
            return 0.0
        jerk = self._active_kind("belt_jerk")
        if jerk is not None:
            return min(max(speed + jerk.value, 0.0), JERK_LIMIT_MPS)
        return speed

    def frame(
        self,
        read: Callable[[], np.ndarray | None],
        shape: tuple[int, int, int],
        camera: Any = None,
    ) -> np.ndarray | None:
        """A camera's frame now: black in a blackout, the last one it delivered again in a
        freeze (none if it has delivered none), else what `read` gives. Every camera of the
        cell has the camera faults, each its own last frame."""
        if self._active:
            if self._active_kind("camera_blackout") is not None:
                black = np.zeros(shape, dtype=np.uint8)
                self._last_frames[camera] = black
                return black.copy()
            if self._active_kind("frame_freeze") is not None:
                last = self._last_frames.get(camera)
                return None if last is None else last.copy()
        image = read()
        if image is not None and self.events:
            self._last_frames[camera] = image
        return image

    # -- the report -------------------------------------------------------------------------

    def summary(self) -> dict[str, Any]:
        """Per kind given: how many were injected, each one's time and effect, and how many
        were due but found nothing to act on (a slip with no cube held, a knock with none
        on the belt) by the end."""
        out: dict[str, Any] = {}
        for name, _ in self.spec.kinds():
            mine = [e for e in self.events if e.kind == name]
            done = [e for e in mine if e.injected_s is not None]
            entry: dict[str, Any] = {
                "injected": len(done),
                "events": [e.as_dict() for e in done],
            }
            if name not in LASTING:
                entry["waiting"] = sum(e in self._armed for e in mine)
            out[name] = entry
        return out
