"""The real receptor R1: a pinhole RGB camera, plus a side view for videos.

Frames are rendered with PyBullet's CPU TinyRenderer without shadows or segmentation
masks: only primitive shapes are in view and there is no floor plane, so a 640×480 frame
costs tens of milliseconds (figures in docs/plant.md). The agent gets pixels only.

The camera frame follows OpenCV: x right, y down, z forward, pixel (u, v) centred at
integer coordinates. The intrinsic matrix is the one the renderer actually produces:
f = (H/2) / tan(fov_v/2) for both axes (square pixels); the principal point is
(W/2, H/2 - 1), not the image centre ((W-1)/2, (H-1)/2): TinyRenderer samples each pixel
at an integer window coordinate (not at the pixel's centre) and flips the rows, which
shifts the image by half a pixel in each axis. Measured with small markers at known
points (tests/plant/test_camera.py): with this K the error is below 0.1 px.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from redcube.plant.config import CameraConfig
from redcube.plant.scenario import CameraFaults

LIGHT_DIRECTION = (0.3, 0.5, 1.0)
"""Fixed light so that renders do not depend on the renderer's defaults."""


def _gl_view(eye: np.ndarray, rot: np.ndarray) -> list[float]:
    """PyBullet view matrix for an OpenCV-convention camera at `eye` with rotation `rot`."""
    forward, down = rot[:, 2], rot[:, 1]
    target = eye + forward
    return list(p.computeViewMatrix(eye.tolist(), target.tolist(), (-down).tolist()))


class Camera:
    """The cell's camera in one physics client; noise and dropout from its own generator."""

    def __init__(
        self, client: int, cfg: CameraConfig, faults: CameraFaults, rng: np.random.Generator
    ) -> None:
        self.client = client
        self.cfg = cfg
        self.faults = faults
        self.rng = rng
        self.position = np.array(cfg.pose.xyz, dtype=float)
        self.rotation = cfg.pose.rotation()
        self._view = _gl_view(self.position, self.rotation)
        self._proj = list(
            p.computeProjectionMatrixFOV(
                cfg.fov_deg, cfg.width / cfg.height, cfg.near, cfg.far, physicsClientId=client
            )
        )

    def intrinsics(self) -> np.ndarray:
        """The 3x3 pinhole matrix K (pixels)."""
        f = (self.cfg.height / 2) / math.tan(math.radians(self.cfg.fov_deg) / 2)
        return np.array(
            [
                [f, 0.0, self.cfg.width / 2],
                [0.0, f, self.cfg.height / 2 - 1],
                [0.0, 0.0, 1.0],
            ]
        )

    def pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Camera position and rotation (columns: x right, y down, z forward) in frame 0."""
        return self.position.copy(), self.rotation.copy()

    def read(self) -> np.ndarray | None:
        """A frame as the agent gets it: (H, W, 3) uint8 RGB, or None when it is lost."""
        if self.faults.dropout > 0.0 and self.rng.random() < self.faults.dropout:
            return None
        image = render(self.client, self.cfg.width, self.cfg.height, self._view, self._proj)
        if self.faults.noise_std > 0.0:
            noisy = image + self.rng.normal(0.0, self.faults.noise_std, image.shape)
            image = np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
        return image


def render(
    client: int, width: int, height: int, view: list[float], proj: list[float]
) -> np.ndarray:
    """Render RGB with the CPU renderer, no shadows, no segmentation mask."""
    _, _, rgba, _, _ = p.getCameraImage(
        width,
        height,
        viewMatrix=view,
        projectionMatrix=proj,
        renderer=p.ER_TINY_RENDERER,
        shadow=0,
        lightDirection=LIGHT_DIRECTION,
        flags=p.ER_NO_SEGMENTATION_MASK,
        physicsClientId=client,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()


def side_view(client: int, width: int, height: int, look_at: np.ndarray) -> np.ndarray:
    """A three-quarter view of the whole cell from beyond the belt's downstream end."""
    eye = look_at + np.array([0.9, 1.4, 0.6])
    view = list(p.computeViewMatrix(eye.tolist(), look_at.tolist(), (0.0, 0.0, 1.0)))
    proj = list(p.computeProjectionMatrixFOV(40.0, width / height, 0.05, 5.0))
    return render(client, width, height, view, proj)
