"""ConveyorCell: the plant the agent runs against, one millisecond at a time.

The agent's only channels are the device interfaces: `apply_effector` / `read_effector`
(a real effector: the arm E1, or any arm the configuration names) and `read_camera` (a
real receptor: the camera R1, or any camera named). Everything else here (cube records,
summary, ground-truth poses, belt speed) is for scoring, tests and videos.

Randomness: one generator seeded from the scenario seed (or the override) spawns four
independent streams, for the belt speed, the cubes, the camera faults (a second camera's
faults come from a stream spawned from the first's, and so on) and the faults of the world
(redcube/plant/faults.py); so the cube sequence and the belt speed depend on the seed
alone, never on how often a camera is read or on which faults are injected, and no global
random state is touched.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
import pybullet as p

from redcube.plant.arm import Arm
from redcube.plant.belt import Belt, BeltSpeed
from redcube.plant.camera import Camera, side_projection, side_view
from redcube.plant.config import CellConfig, placement_problems
from redcube.plant.cubes import CubeDraw, CubeRecord, create_cube_body, draw_cube
from redcube.plant.faults import FaultInjector
from redcube.plant.scenario import Scenario, cubes_reach_m, fault_problems
from redcube.plant.scene import (
    CONTAINER_RGBA,
    DT_S,
    add_container,
    add_floor,
    configure,
    connect,
    show_floor,
)
from redcube.plant.scoring import Container, Scorer

CAP_EXTRA_S = 30.0
"""The run stops at duration_s + this, whatever the cubes are doing."""


class ConveyorCell:
    """A headless (or GUI) PyBullet conveyor cell driven by a scenario."""

    dt_ms = 1

    def __init__(
        self,
        config: CellConfig | None = None,
        scenario: Scenario | None = None,
        seed: int | None = None,
        gui: bool = False,
    ) -> None:
        self.config = config or CellConfig()
        self.scenario = scenario or Scenario()
        self.seed = self.scenario.seed if seed is None else int(seed)
        _check_fits(self.config, self.scenario)
        placement = placement_problems(self.config)
        if placement:
            raise ValueError(placement[0][1])
        belt_rng, cube_rng, camera_rng, fault_rng = np.random.default_rng(self.seed).spawn(4)
        layout = self.config.arm_layout()
        cameras = self.config.camera_layout()
        camera_rngs = [camera_rng, *camera_rng.spawn(len(cameras) - 1)]
        self.client = connect(gui)
        configure(self.client, self.config.physics)
        self.floor = add_floor(self.client)
        self.container_bodies = {
            name: add_container(self.client, box) for name, (_, box) in layout.items()
        }
        """Each arm's container, by the arm's name."""
        self.belt = Belt(self.client, self.config.belt, follow_slats=gui)
        self.arms = {name: Arm(self.client, arm, DT_S) for name, (arm, _) in layout.items()}
        """Every arm by device name (E1 alone unless the configuration names `arms`)."""
        self.cameras = {
            name: Camera(self.client, cfg, self.scenario.camera, rng)
            for (name, cfg), rng in zip(cameras.items(), camera_rngs, strict=True)
        }
        """Every camera by device name (R1 alone unless the configuration names `cameras`)."""
        self.arm = next(iter(self.arms.values()))
        """The first arm (the only one of the default cell)."""
        self.camera = next(iter(self.cameras.values()))
        """The first camera (the only one of the default cell)."""
        self.container_body = next(iter(self.container_bodies.values()))
        boxes = [box for _, box in layout.values()]
        self._background = [
            self.floor,
            *self.container_bodies.values(),
            *self.belt.bodies,
            *self.belt.slats,
        ]
        """What the composited pictures hold: drawn once, hidden while windows are drawn."""
        self._side_views: dict[tuple[int, int], Any] = {}
        for camera in self.cameras.values():
            camera.before_full = self.belt.sync_slats
            if camera.cfg.render == "composited":
                camera.composite(self.belt, boxes, self._background, self._hidden, gui=gui)
        self.speed = BeltSpeed(self.scenario.belt.speed_mps, belt_rng)
        self.belt.set_speed(self.speed.value)
        containers = {name: Container(box) for name, (_, box) in layout.items()}
        self.scorer = Scorer(self.client, self.arms, self.belt, containers, DT_S)
        self.faults = FaultInjector(
            self.scenario.faults,
            self.scenario.duration_s,
            fault_rng,
            self.client,
            list(self.arms.values()),
            self.belt,
            self.scorer,
            self.config.physics.gravity,
        )
        """The scenario's faults of the world (redcube/plant/faults.py)."""
        self._cube_rng = cube_rng
        self._next: CubeDraw = draw_cube(self.scenario.cubes, cube_rng)
        self._next_at_travel = 0.0
        self.tick = 0
        self._spawn_end = round(self.scenario.duration_s * 1000)
        self.cubes: list[CubeRecord] = []
        self._closed = False
        self.profile: StepProfile | None = None
        """Set a StepProfile to account for the time of each phase of a step and of the
        device reads (benchmarks/plant.py); None costs nothing."""
        arms = tuple(self.arms.values())
        actuate = self.arm.actuate if len(arms) == 1 else partial(_actuate_all, arms)
        self._phases = (
            ("arm_command", actuate),
            ("spawning", self._spawn_due),
            ("physics", self._simulate),
            ("faults", self._inject_faults),
            ("belt", self._move_belt),
            ("scoring", self._score),
        )

    # -- time -----------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        """Simulated time in seconds."""
        return self.tick * DT_S

    @property
    def spawning(self) -> bool:
        """Whether the spawn window is still open."""
        return self.tick < self._spawn_end

    @property
    def cap_tick(self) -> int:
        """The tick at which the run is stopped whatever happens."""
        return round((self.scenario.duration_s + CAP_EXTRA_S) * 1000)

    @property
    def finished(self) -> bool:
        """Spawn window over and every cube has a final outcome, or the time cap reached."""
        if self.tick >= self.cap_tick:
            return True
        return not self.spawning and not self.scorer.live  # live: spawned, not yet final

    def step(self) -> None:
        """Advance 1 ms: effector command, spawning, physics, belt, scoring."""
        if self.tick >= self.cap_tick:
            return
        profile = self.profile
        if profile is None:
            for _, phase in self._phases:
                phase()
            return
        clock = profile.clock
        for name, phase in self._phases:
            start = clock()
            phase()
            profile.seconds[name] += clock() - start
        profile.steps += 1

    def _hidden(self) -> list[tuple[int, int, int, tuple[float, ...]]]:
        """The background's visible shapes, to hide while only the foreground is drawn."""
        boxes = [(body, -1, -1, CONTAINER_RGBA) for body in self.container_bodies.values()]
        return [*boxes, *self.belt.drawn_visuals()]

    def _spawn_due(self) -> None:
        if self.tick < self._spawn_end and self.belt.travel >= self._next_at_travel:
            self._spawn()

    def _simulate(self) -> None:
        p.stepSimulation(physicsClientId=self.client)
        self.tick += 1

    def _inject_faults(self) -> None:
        self.faults.step(self.time_s)

    def _move_belt(self) -> None:
        self.belt.advance(DT_S, self.faults.belt_speed(self.speed.advance(DT_S)))

    def _score(self) -> None:
        self.scorer.update(self.time_s)
        if self.tick >= self.cap_tick:
            self.scorer.stop(self.time_s)

    def _spawn(self) -> None:
        draw = self._next
        cfg = self.config.belt
        belt = self.belt
        along = cfg.spawn_margin + draw.size_m / 2
        lateral = np.array([-belt.direction[1], belt.direction[0], 0.0]) * draw.lateral_m
        pos = belt.start + belt.direction * along + lateral
        pos[2] = belt.top + draw.size_m / 2 + 1e-4
        spec = self.scenario.cubes
        mass = spec.density_kgm3 * draw.size_m**3
        body = create_cube_body(
            self.client,
            draw,
            pos,
            cfg.pose.rpy[2],
            belt.direction * belt.speed,
            mass,
            spec.friction,
        )
        record = CubeRecord(
            id=len(self.cubes),
            color=draw.color,
            target=draw.target,
            size_m=draw.size_m,
            spawn_s=self.time_s,
            yaw_deg=draw.yaw_deg,
            lateral_m=draw.lateral_m,
            mass_kg=mass,
            belt_speed_mps=float(belt.speed),
            rgb=draw.rgb,
        )
        self.cubes.append(record)
        self.scorer.add(record, body)
        self._next = draw_cube(spec, self._cube_rng)
        self._next_at_travel = belt.travel + self._next.gap_m

    # -- device interfaces --------------------------------------------------------------------

    def apply_effector(self, m_dp: np.ndarray, w_e: float, arm: str | None = None) -> None:
        """Real effector input of an arm (default: the first): motor increments (motor
        rad) and gripper opening (m); takes effect from the next step."""
        self._arm(arm).command(m_dp, w_e)

    def read_effector(self, arm: str | None = None) -> dict[str, Any]:
        """Real effector output of an arm (default: the first): {"m_c": motor positions
        (6,), "w_c": opening (m)}."""
        device = self._arm(arm)
        if self.profile is None:
            return device.read()
        key = "arm_read" if len(self.arms) == 1 else f"arm_read {arm or next(iter(self.arms))}"
        return self.profile.time(key, device.read)

    def read_camera(self, camera: str | None = None) -> np.ndarray | None:
        """Real receptor output of a camera (default: the first): the RGB frame rendered
        now, or None if it is lost (a blackout's black frame, or a freeze's last frame
        again, when the scenario says)."""
        device = self._camera(camera)
        shape = (device.cfg.height, device.cfg.width, 3)
        if self.profile is None:
            return self.faults.frame(device.read, shape, device)
        key = "camera" if len(self.cameras) == 1 else f"camera {camera or next(iter(self.cameras))}"
        return self.profile.time(key, lambda: self.faults.frame(device.read, shape, device))

    def camera_intrinsics(self, camera: str | None = None) -> np.ndarray:
        """A camera's 3x3 pinhole matrix K."""
        return self._camera(camera).intrinsics()

    def camera_pose(self, camera: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """A camera's position and rotation in frame 0 (x right, y down, z forward)."""
        return self._camera(camera).pose()

    def _arm(self, name: str | None) -> Arm:
        return self.arm if name is None else self.arms[name]

    def _camera(self, name: str | None) -> Camera:
        return self.camera if name is None else self.cameras[name]

    # -- ground truth, reports, videos ----------------------------------------------------

    @property
    def belt_speed(self) -> float:
        """Ground-truth belt speed (m/s) for the coming step; not an agent channel."""
        return self.belt.speed

    def cube_pose(self, cube_id: int) -> tuple[np.ndarray, np.ndarray] | None:
        """Ground-truth position and 3x3 rotation of a cube that is still simulated."""
        body = self.scorer.body_of(cube_id)
        if body is None:
            return None
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return np.array(pos), np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)

    def tcp_pose(self, arm: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Ground-truth TCP position and rotation of an arm (default: the first) in frame 0."""
        return self._arm(arm).tcp_pose()

    def render_side_view(self, width: int, height: int) -> np.ndarray:
        """An (H, W, 3) uint8 view of the whole cell for videos (not an agent channel):
        composited like the camera's frames when the camera composites (for a person's
        eyes, not pixel-exact: see compositing.SideView), else rendered whole."""
        if self.camera.render_mode == "composited":
            side = self._side_views.get((width, height))
            if side is None:
                from redcube.plant.compositing import SideView

                side = SideView(
                    self.client,
                    side_projection(width, height),
                    self.belt,
                    [box for _, box in self.config.arm_layout().values()],
                    self._background,
                    self._hidden,
                    arm=self.arm.body,
                )
                self._side_views[(width, height)] = side
            return side.frame()
        self.belt.sync_slats()
        show_floor(self.client, self.floor, True)
        try:
            return side_view(self.client, width, height)
        finally:
            show_floor(self.client, self.floor, False)

    def summary(self) -> dict[str, Any]:
        """Counts by target flag and outcome, by arm (what each binned in its container),
        cubes taken by two arms, collisions between arms, how the cameras rendered their
        frames, and every cube's record."""
        targets = [c for c in self.cubes if c.target]
        others = [c for c in self.cubes if not c.target]
        arms = {
            name: {
                "targets_binned": sum(c.target and c.binned_by == name for c in self.cubes),
                "non_targets_binned": sum(not c.target and c.binned_by == name for c in self.cubes),
                "grasps": sum(name in c.grasped_by for c in self.cubes),
            }
            for name in self.arms
        }
        return {
            "seed": self.seed,
            "time_s": self.time_s,
            "finished": self.finished,
            "targets_spawned": len(targets),
            "targets_binned": sum(c.outcome == "binned" for c in targets),
            "targets_missed": sum(c.outcome == "missed" for c in targets),
            "targets_dropped": sum(c.outcome == "dropped" for c in targets),
            "non_targets_spawned": len(others),
            "non_targets_binned": sum(c.outcome == "binned" for c in others),
            "arms": arms,
            "taken_by_two_arms": sum(c.shared for c in self.cubes),
            "arm_collisions": self.scorer.collisions.summary(),
            "camera": self.camera.stats(),
            "faults": self.faults.summary(),
            "cameras": {name: camera.stats() for name, camera in self.cameras.items()},
            "cubes": [c.as_dict() for c in self.cubes],
        }

    def close(self) -> None:
        """Disconnect the physics client (safe to call twice)."""
        if not self._closed:
            p.disconnect(physicsClientId=self.client)
            self._closed = True

    def __enter__(self) -> ConveyorCell:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass
class StepProfile:
    """Where a cell's time goes: seconds (by `clock`) of each phase of its steps (arm
    command, spawning, physics, belt, scoring) and of its device reads (arm, camera; each
    by name when the cell has several)."""

    clock: Callable[[], float] = time.perf_counter
    seconds: defaultdict[str, float] = field(default_factory=lambda: defaultdict(float))
    steps: int = 0

    def time(self, name: str, call: Callable[[], Any]) -> Any:
        start = self.clock()
        try:
            return call()
        finally:
            self.seconds[name] += self.clock() - start


def _actuate_all(arms: tuple[Arm, ...]) -> None:
    for arm in arms:
        arm.actuate()


def _check_fits(config: CellConfig, scenario: Scenario) -> None:
    """Refuse a scenario whose cubes would not fit on this belt, or whose faults cannot be."""
    for _, message, hint in fault_problems(scenario):
        raise ValueError(f"{message} ({hint})")
    reach = cubes_reach_m(scenario)
    if reach > config.belt.width / 2:
        raise ValueError(
            f"cubes reach {reach:.3f} m from the belt's centre line, "
            f"beyond its half-width {config.belt.width / 2:.3f} m"
        )
