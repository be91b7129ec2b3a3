"""Rendered test images for the agent's vision: the conveyor cell's own camera and belt.

A `BeltScene` is a ConveyorCell that is never stepped (so it spawns nothing): cubes are
placed as static visual boxes resting on the belt, and each frame comes from the cell's
camera (TinyRenderer, 640x480, 45° vertical field of view, pose from CellConfig: 0.45 m
above the belt at (-0.25, 0.40, 0.55), looking straight down, image rows along +x), with
the camera's own seeded Gaussian noise when asked for.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from redcube.plant import CellConfig, ConveyorCell, Scenario

RED = (0.85, 0.10, 0.10)
GREY = (0.6, 0.62, 0.65, 1.0)
"""The arm's grey, for plates that hide part of a cube."""


Box = tuple[Sequence[float], Sequence[float]]
"""A grey box: half extents and centre (m, frame 0)."""


@dataclass(frozen=True)
class Cube:
    """A cube resting on the belt: edge (m), centre x and y in frame 0 (m), yaw (deg)."""

    size: float
    x: float
    y: float
    yaw_deg: float = 0.0
    rgb: tuple[float, float, float] = RED


class BeltScene:
    """The cell's belt and camera, with cubes placed by hand for each frame."""

    def __init__(self, noise_std: float = 0.0, seed: int = 0) -> None:
        scenario = Scenario.model_validate(
            {"seed": seed, "duration_s": 0.001, "camera": {"noise_std": noise_std}}
        )
        self.cell = ConveyorCell(CellConfig(), scenario)
        self.belt_height = float(self.cell.config.belt.pose.xyz[2])
        centre, rotation = self.cell.camera_pose()
        self.X_0C = pin.SE3(rotation, centre)

    def render(self, cubes: Sequence[Cube], occluders: Sequence[Box] = ()) -> np.ndarray:
        """One camera frame with these cubes and grey boxes in view; the bodies are
        removed again afterwards."""
        client = self.cell.client
        bodies = [self._box([c.size / 2] * 3, [c.x, c.y, self.belt_height + c.size / 2],
                            c.yaw_deg, (*c.rgb, 1.0)) for c in cubes]
        bodies += [self._box(half, centre, 0.0, GREY) for half, centre in occluders]
        try:
            return self.cell.read_camera()
        finally:
            for body in bodies:
                p.removeBody(body, physicsClientId=client)

    def _box(self, half: Sequence[float], centre: Sequence[float], yaw_deg: float,
             rgba: Sequence[float]) -> int:
        client = self.cell.client
        shape = p.createVisualShape(p.GEOM_BOX, halfExtents=list(half), rgbaColor=list(rgba),
                                    physicsClientId=client)
        quat = p.getQuaternionFromEuler((0.0, 0.0, math.radians(yaw_deg)))
        return p.createMultiBody(0.0, -1, shape, list(centre), quat, physicsClientId=client)

    def close(self) -> None:
        self.cell.close()


@pytest.fixture(scope="module")
def scene() -> Iterator[BeltScene]:
    """A noise-free scene shared by a test module."""
    s = BeltScene()
    yield s
    s.close()


@pytest.fixture(scope="module")
def noisy_scene() -> Iterator[BeltScene]:
    """The same scene with Gaussian pixel noise of std 8 (0–255 scale)."""
    s = BeltScene(noise_std=8.0, seed=1)
    yield s
    s.close()
