"""`--video`: an MP4 of the camera image beside a side view of the cell, per camera frame."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

SIDE_W, SIDE_H = 480, 360
"""Each half of a frame is scaled to this size."""


class VideoWriter:
    """Writes one video frame for every camera frame (25 per second of simulated time)."""

    def __init__(self, path: Path, cell: Any, fps: int = 25) -> None:
        import imageio.v2 as imageio

        self.cell = cell
        self.writer = imageio.get_writer(
            str(path), fps=fps, codec="libx264", quality=6, macro_block_size=8
        )
        self.last = np.zeros((SIDE_H, SIDE_W, 3), dtype=np.uint8)

    def frame(self, image: np.ndarray | None) -> None:
        import cv2

        if image is not None:
            self.last = cv2.resize(image, (SIDE_W, SIDE_H), interpolation=cv2.INTER_AREA)
        side = self.cell.render_side_view(SIDE_W, SIDE_H)
        frame = np.concatenate([self.last, side], axis=1)
        label = f"t = {self.cell.time_s:6.2f} s"
        for color, thickness in (
            ((255, 255, 255), 3),
            ((0, 0, 0), 1),
        ):  # outlined: readable on any background
            cv2.putText(
                frame, label, (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.6, color, thickness, cv2.LINE_AA
            )
        self.writer.append_data(frame)

    def close(self) -> None:
        self.writer.close()
