"""The real receptor R1: a pinhole RGB camera, plus a side view for videos.

Frames are PyBullet's CPU TinyRenderer's, without shadows or segmentation masks: only
primitive shapes are in view and there is no floor plane. By default they are composited
(`camera.render: composited`, redcube/plant/compositing.py): the belt's picture is put
together from pictures rendered once, and only the arm, the gripper and the cubes are
rendered, in windows around them; the pixels are the full render's (`camera.render:
full`), at a few per cent of the cost (figures in docs/plant.md). The agent gets pixels
only; noise and dropout are applied to the frame, whichever way it was rendered.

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
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pybullet as p

from redcube.plant.config import CameraConfig, ContainerConfig
from redcube.plant.rendering import LIGHT_DIRECTION, Projection, render
from redcube.plant.scenario import CameraFaults

__all__ = ["LIGHT_DIRECTION", "Camera", "render", "side_projection", "side_view"]


def _gl_view(eye: np.ndarray, rot: np.ndarray) -> list[float]:
    """PyBullet view matrix for an OpenCV-convention camera at `eye` with rotation `rot`."""
    forward, down = rot[:, 2], rot[:, 1]
    target = eye + forward
    return list(p.computeViewMatrix(eye.tolist(), target.tolist(), (-down).tolist()))


class Camera:
    """The cell's camera in one physics client; noise and dropout from its own generator.

    It renders in full until `composite` is called, and then composites every frame it
    can (`render_mode`); `stats()` says how many frames were rendered in full and why.
    """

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
        self.projection = Projection(cfg.width, cfg.height, self._view, self._proj)
        self.render_mode = "full"
        self.why_full: str | None = None
        """Why a camera asked to composite renders in full, if it does."""
        self._compositor: Any = None
        self.before_full: Callable[[], None] | None = None
        """Called before a whole frame is rendered (the cell places the drawn slats)."""
        self.frames = 0

    def composite(
        self,
        belt: Any,
        container: ContainerConfig | list[ContainerConfig],
        background: list[int],
        hidden: Callable[[], list[Any]],
        gui: bool = False,
    ) -> None:
        """Composite frames from now on (see redcube/plant/compositing.py), if the pose
        allows it; otherwise keep rendering in full and say why, once."""
        from redcube.plant.compositing import Compositor, compositing_problem

        problem = (
            "a GUI window is open (the belt would blink in it while windows are drawn)"
            if gui
            else compositing_problem(belt.cfg, self.projection)
        )
        if problem is not None:
            self.why_full = problem
            warnings.warn(
                f"camera.render is 'composited' but {problem}: every frame is rendered in full",
                RuntimeWarning,
                stacklevel=3,
            )
            return
        self._compositor = Compositor(
            self.client, self.projection, belt, container, background, hidden
        )
        self.render_mode = "composited"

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

    def frame(self) -> np.ndarray:
        """The scene as the camera sees it now, before noise: (H, W, 3) uint8 RGB."""
        self.frames += 1
        if self._compositor is not None:
            return self._compositor.frame()
        return self.full_frame()

    def full_frame(self) -> np.ndarray:
        """The scene rendered whole, the reference the composited frames equal."""
        if self.before_full is not None:
            self.before_full()
        return render(self.client, self.cfg.width, self.cfg.height, self._view, self._proj)

    def read(self) -> np.ndarray | None:
        """A frame as the agent gets it: (H, W, 3) uint8 RGB, or None when it is lost."""
        if self.faults.dropout > 0.0 and self.rng.random() < self.faults.dropout:
            return None
        image = self.frame()
        if self.faults.noise_std > 0.0:
            noisy = image + self.rng.normal(0.0, self.faults.noise_std, image.shape)
            image = np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
        return image

    def stats(self) -> dict[str, Any]:
        """How the frames were rendered: mode, frames, those rendered in full, and why."""
        comp = self._compositor
        full = self.frames if comp is None else comp.full_frames
        return {
            "render": self.render_mode,
            "frames": self.frames,
            "full_frames": full,
            "why_full": self.why_full,
        }


SIDE_LOOK_AT = (0.08, 0.08, 0.05)
SIDE_EYE_OFFSET = (1.08, -0.74, 2.31)
"""From high above the container's side, about 60 degrees up: steep enough to see every
corner of the container's floor over its walls, so a binned cube stays in sight wherever
it lies (from 20 degrees up the near wall hid the floor), with the arm and the belt behind."""
SIDE_FOV_DEG = 30.0


def side_projection(width: int, height: int) -> Projection:
    """The side view's camera: a three-quarter view of the whole cell from high above the
    container's side, SIDE_FOV_DEG of vertical field of view."""
    look_at = np.array(SIDE_LOOK_AT)
    eye = look_at + np.array(SIDE_EYE_OFFSET)
    view = list(p.computeViewMatrix(eye.tolist(), look_at.tolist(), (0.0, 0.0, 1.0)))
    proj = list(p.computeProjectionMatrixFOV(SIDE_FOV_DEG, width / height, 0.05, 5.0))
    return Projection(width, height, view, proj)


def side_view(client: int, width: int, height: int) -> np.ndarray:
    """The side view rendered whole (the floor must be made visible for it)."""
    m = side_projection(width, height)
    return render(client, width, height, m.view, m.proj)
