"""`--video`: an MP4 of the camera image beside a side view of the cell, per camera frame,
with the time, the behaviours, the score and the receptor's reports (overlay.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from redcube.plant.overlay import Overlay

SIDE_W, SIDE_H = 480, 360
"""The side view's size; the camera's panel is as tall (redcube/plant/overlay.py)."""


class VideoWriter:
    """Writes one video frame for every camera frame (25 per second of simulated time)."""

    def __init__(self, path: Path, cell: Any, fps: int = 25, camera: str = "R1") -> None:
        import imageio.v2 as imageio

        self.cell = cell
        self.writer = imageio.get_writer(
            str(path), fps=fps, codec="libx264", quality=6, macro_block_size=8
        )
        self.overlay = Overlay(cell, (SIDE_W, SIDE_H), camera)

    def watch(self, view: Any, reports: Any) -> None:
        """Show each subsystem's behaviour and these receptor reports (overlay.py)."""
        self.overlay.watch(view, reports)

    def frame(self, image: np.ndarray | None) -> None:
        """One frame: `image` is the camera's (None: the frame was lost)."""
        side = self.cell.render_side_view(SIDE_W, SIDE_H)
        panel = self.overlay.camera_panel(image)
        self.writer.append_data(self.overlay.compose(panel, side, self.cell.time_s))

    def close(self) -> None:
        self.writer.close()
