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

With several arms (each with its own container): a cube is held by the arm whose two
fingers touch it (`grasped_by` lists every arm that lifted it); it is `binned` by the arm
whose container it comes to rest in; it is `shared` (taken by two arms) when a second arm
lifts it, or touches it while another holds it. Contacts between two arms' bodies (any
link, the fingers too), from the same contact points, are counted as collisions
(`ArmCollisions`): one for each spell of consecutive ticks in contact.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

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
    holder: str | None = None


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


@dataclass
class _Spell:
    arms: tuple[str, str]
    start_s: float
    ticks: int = 1
    links: set[tuple[int, int]] = field(default_factory=set)


class ArmCollisions:
    """Contact between two arms' bodies, tick by tick: every spell of consecutive ticks
    in which two arms touch is one collision."""

    KEEP = 20
    """At most this many collisions are listed in the report (all are counted)."""

    def __init__(self, client: int, arms: Mapping[str, Arm]) -> None:
        self.client = client
        self.names = {arm.body: name for name, arm in arms.items()}
        self.order = {name: i for i, name in enumerate(arms)}
        self.links = {name: _link_names(client, arm.body) for name, arm in arms.items()}
        self.count = 0
        self.ticks = 0
        self.spells: list[_Spell] = []
        self._open: dict[tuple[str, str], _Spell] = {}

    def update(self, time_s: float, contacts: Mapping[str, list[Any]]) -> None:
        """Account this tick's contact points of every arm (each arm's, as bodyA)."""
        touching: dict[tuple[str, str], set[tuple[int, int]]] = {}
        for name, points in contacts.items():
            for c in points:
                other = self.names.get(c[2])
                if other is not None and self.order[other] > self.order[name]:
                    touching.setdefault((name, other), set()).add((c[3], c[4]))
        for pair in [k for k in self._open if k not in touching]:
            del self._open[pair]
        for pair, links in touching.items():
            self.ticks += 1
            spell = self._open.get(pair)
            if spell is None:
                spell = self._open[pair] = _Spell(pair, time_s)
                self.count += 1
                if len(self.spells) < self.KEEP:
                    self.spells.append(spell)
            else:
                spell.ticks += 1
            spell.links |= links

    def summary(self) -> dict[str, Any]:
        """Collisions counted, ticks in contact, and the first KEEP collisions (the arms,
        when it began, how long it lasted, which links of each touched)."""
        return {
            "count": self.count,
            "contact_ms": self.ticks,
            "first": [
                {
                    "arms": list(s.arms),
                    "t_s": s.start_s,
                    "ms": s.ticks,
                    "links": sorted(
                        [self.links[s.arms[0]][a], self.links[s.arms[1]][b]] for a, b in s.links
                    ),
                }
                for s in self.spells
            ],
        }


def _link_names(client: int, body: int) -> dict[int, str]:
    """A body's link names by PyBullet link index (-1: the base link)."""
    out = {-1: p.getBodyInfo(body, physicsClientId=client)[0].decode()}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        out[j] = p.getJointInfo(body, j, physicsClientId=client)[12].decode()
    return out


class Scorer:
    """Per-step bookkeeping of every cube still without a final outcome."""

    def __init__(
        self,
        client: int,
        arm: Arm | Mapping[str, Arm],
        belt: Belt,
        container: Container | Mapping[str, Container],
        dt: float,
    ) -> None:
        self.client = client
        self.arms = {"E1": arm} if isinstance(arm, Arm) else dict(arm)
        """Every arm by name; `containers` holds each one's container."""
        self.containers = {"E1": container} if isinstance(container, Container) else dict(container)
        self.arm = next(iter(self.arms.values()))
        self.container = next(iter(self.containers.values()))
        self.belt = belt
        self.dt = dt
        self.live: dict[int, _Live] = {}
        self.binned_bodies: dict[int, int] = {}
        self.collisions = ArmCollisions(client, self.arms)

    def add(self, record: CubeRecord, body: int) -> None:
        """Start following a newly spawned cube."""
        self.live[record.id] = _Live(record, body, self.belt.top + record.size_m / 2)

    def body_of(self, cube_id: int) -> int | None:
        """The PyBullet body of a live or binned (kept) cube; None once it was removed."""
        item = self.live.get(cube_id)
        return item.body if item else self.binned_bodies.get(cube_id)

    def update(self, time_s: float) -> None:
        """Advance every live cube's grasp/release/rest state by one step."""
        touching = self._arm_contacts(time_s)
        for item in list(self.live.values()):
            pos = p.getBasePositionAndOrientation(item.body, physicsClientId=self.client)[0]
            by = touching.get(item.body, {})
            gripping = [name for name, (left, right) in by.items() if left and right]
            if gripping:
                arm = item.holder if item.holder in gripping else gripping[0]
                if item.touch_error_mm is None:
                    tcp = self.arms[arm].tcp_pose()[0]
                    item.touch_error_mm = float(np.linalg.norm(tcp - np.array(pos)) * 1000.0)
                self._holding(item, arm, pos, self._touches_belt(item.body), time_s)
            else:
                self._not_holding(item, time_s)
            if item.held and any(name != item.holder for name in by):
                item.record.shared = True
            self._check_rest(item, pos, bool(by), time_s)

    def _arm_contacts(self, time_s: float) -> dict[int, dict[str, tuple[bool, bool]]]:
        """For each body an arm touches: by arm, (left finger, right finger). Contacts
        between arms are counted as collisions on the way."""
        out: dict[int, dict[str, tuple[bool, bool]]] = {}
        points = {}
        for name, arm in self.arms.items():
            fl, fr = arm.fingers
            points[name] = p.getContactPoints(bodyA=arm.body, physicsClientId=self.client)
            for c in points[name]:
                other, link = c[2], c[3]
                by = out.setdefault(other, {})
                left, right = by.get(name, (False, False))
                by[name] = (left or link == fl, right or link == fr)
        if len(self.arms) > 1:
            self.collisions.update(time_s, points)
        return out

    def _touches_belt(self, body: int) -> bool:
        carriers = self.belt.bodies
        return any(
            c[2] in carriers for c in p.getContactPoints(bodyA=body, physicsClientId=self.client)
        )

    def _holding(self, item: _Live, arm: str, pos: Vec3, on_belt: bool, time_s: float) -> None:
        item.lost_ticks = 0
        rec = item.record
        if item.held and arm != item.holder:  # handed from one arm to the other
            self._taken_by(item, arm)
        if item.held or on_belt or pos[2] < item.rest_z + LIFT_MARGIN_M:
            return
        item.held = item.lifted = True
        self._taken_by(item, arm)
        if rec.grasp_s is None:
            rec.grasp_s = time_s
            rec.grasp_error_mm = item.touch_error_mm

    @staticmethod
    def _taken_by(item: _Live, arm: str) -> None:
        rec = item.record
        item.holder = arm
        if arm not in rec.grasped_by:
            rec.grasped_by.append(arm)
        if len(rec.grasped_by) > 1:
            rec.shared = True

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
        box = self._container_of(pos)
        if box is not None:
            item.record.binned_by = box
            self._finish(item, "binned", time_s)
        else:
            self._finish(item, "dropped" if item.lifted else "missed", time_s)

    def _container_of(self, pos: Vec3) -> str | None:
        """The arm whose container holds this point, if any."""
        xyz = np.array(pos)
        for name, box in self.containers.items():
            if box.contains(xyz):
                return name
        return None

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
            box = None if item.held else self._container_of(pos)
            if item.held:
                outcome = "held"
            elif box is not None:
                outcome = "binned"
                item.record.binned_by = box
            elif self._on_belt(pos):
                outcome = "on_belt"
            else:
                outcome = "dropped" if item.lifted else "missed"
            self._finish(item, outcome, time_s)
