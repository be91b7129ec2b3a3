"""What a video frame shows besides the pictures: panel labels, the time, each subsystem's
behaviour, the score so far, and on the camera's panel what the receptor reported.

A frame is laid out as

    +----------------------------------------------------------------+
    | t = 2.40 s   red cubes: 0 binned, 0 missed, 0 dropped of 1 ...  |  status bar
    | [c1 Pick] [e1_1 Move] [r1_1 Measure]                           |
    +------------------+---------------------------------------------+
    | camera R1        | side view                                   |
    | (cropped to the  |                                             |
    |  belt, scaled)   |                                             |
    +------------------+---------------------------------------------+

The camera's panel is the camera image cropped to the columns that see the belt (the rest
is background the renderer leaves white) and scaled to the panel's height; on it, when the
receptor reading the camera reported in the frame's tick, the reported cube's top face
(its pose in the camera frame, `T_C…`, and its width `w`, see
`redcube.runtime.observe.camera_reports`) and its x and y axes, with the width in mm; when
it looked and found nothing, "no red cube"; a lost frame keeps the last image, marked.

Behaviours come from the run's view (`Plant.observe`); without one (a cell driven by hand)
the bar shows the time and the score only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from redcube.runtime.observe import CameraReport, RunView
from redcube.view.palette import behaviour_rgb

BAR_H = 56
"""Height of the status bar above the panels."""
LABEL = (255, 255, 255)
SHADE = (32, 32, 36)
REPORT = (255, 214, 0)
AXIS_X, AXIS_Y = (235, 60, 50), (60, 200, 80)
FONT = cv2.FONT_HERSHEY_SIMPLEX
CROP_MARGIN_M = -0.004
"""How far beside the belt the camera's panel reaches (negative: just inside its edges,
so no background shows)."""


@dataclass(frozen=True)
class Layout:
    """Where things go in a frame of `width` x `height`: the columns of the camera image
    the camera's panel shows (`crop`, u0..u1, of an image `image_height` tall), that
    panel's size once scaled, and the side view's size."""

    crop: tuple[int, int]
    camera_size: tuple[int, int]
    side_size: tuple[int, int]
    width: int
    height: int
    image_height: int

    @property
    def scale(self) -> float:
        """Panel pixels per camera pixel."""
        return self.camera_size[1] / self.image_height


def layout(cell: Any, side_size: tuple[int, int]) -> Layout:
    """The frame's layout for this cell: the camera panel cropped to the belt (the columns
    where the belt's top, narrowed by 4 mm, lands in the image) and as tall as the
    side view; the frame's width a multiple of 16 (the video codec's blocks)."""
    cfg = cell.config.camera
    width, height = cfg.width, cfg.height
    u0, u1 = _belt_columns(cell, width)
    side_w, side_h = side_size
    camera_w = max(2, int(round((u1 - u0) * side_h / height)) // 2 * 2)
    total = -(-(camera_w + side_w) // 16) * 16
    return Layout((u0, u1), (camera_w, side_h), side_size, total, BAR_H + side_h, height)


def _belt_columns(cell: Any, width: int) -> tuple[int, int]:
    """The image columns that see the belt's top, CROP_MARGIN_M wider on each side;
    the whole width when the belt is not in view."""
    belt = cell.config.belt
    rotation = belt.pose.rotation()
    half = np.array([belt.length / 2, belt.width / 2 + CROP_MARGIN_M, 0.0])
    corners = [
        np.array(belt.pose.xyz) + rotation @ (half * np.array([sx, sy, 1.0]))
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]
    position, camera_rotation = cell.camera_pose()
    K = np.asarray(cell.camera_intrinsics(), dtype=float)
    eye = (np.array(corners) - position) @ camera_rotation  # in the optical frame
    if np.any(eye[:, 2] <= 1e-6):
        return (0, width)
    u = (eye[:, 0] / eye[:, 2]) * K[0, 0] + K[0, 2]
    u0, u1 = int(np.floor(max(0.0, u.min()))), int(np.ceil(min(float(width), u.max())))
    return (u0, u1) if u1 - u0 >= 16 else (0, width)


@dataclass
class Score:
    """The score so far: red cubes (targets) binned, missed, dropped, of those spawned;
    other cubes binned (wrongly), of those spawned."""

    binned: int = 0
    missed: int = 0
    dropped: int = 0
    targets: int = 0
    others_binned: int = 0
    others: int = 0

    @classmethod
    def of(cls, cubes: Sequence[Any]) -> Score:
        s = cls()
        for c in cubes:
            if c.target:
                s.targets += 1
                s.binned += c.outcome == "binned"
                s.missed += c.outcome == "missed"
                s.dropped += c.outcome == "dropped"
            else:
                s.others += 1
                s.others_binned += c.outcome == "binned"
        return s

    def text(self) -> str:
        return (
            f"red cubes: {self.binned} binned, {self.missed} missed, {self.dropped} dropped "
            f"of {self.targets}   other cubes binned: {self.others_binned} of {self.others}"
        )


class Overlay:
    """Composes video frames for one cell: layout, labels, status bar and reports."""

    def __init__(self, cell: Any, side_size: tuple[int, int], camera: str = "R1") -> None:
        self.cell = cell
        self.camera = camera
        self.layout = layout(cell, side_size)
        self.K = np.asarray(cell.camera_intrinsics(), dtype=float)
        self.view: RunView | None = None
        self.reports: list[CameraReport] = []
        self.last_image: np.ndarray | None = None

    def watch(self, view: RunView, reports: Sequence[CameraReport]) -> None:
        """Show the behaviours and these reports from now on."""
        self.view = view
        self.reports = list(reports)

    def camera_panel(self, image: np.ndarray | None) -> np.ndarray:
        """The camera image cropped and scaled; None (a lost frame) keeps the last one."""
        lost = image is None
        if image is not None:
            self.last_image = image
        source = self.last_image
        w, h = self.layout.camera_size
        if source is None:
            panel = np.zeros((h, w, 3), dtype=np.uint8)
        else:
            u0, u1 = self.layout.crop
            panel = cv2.resize(
                np.ascontiguousarray(source[:, u0:u1]), (w, h), interpolation=cv2.INTER_AREA
            )
        if lost:
            _tag(panel, "frame lost", (8, h - 12), (200, 60, 60))
        return panel

    def compose(self, camera: np.ndarray, side: np.ndarray, t_s: float) -> np.ndarray:
        """The whole frame from the camera panel and the side view (both already sized)."""
        L = self.layout
        frame = np.full((L.height, L.width, 3), SHADE, dtype=np.uint8)
        cam_w, cam_h = L.camera_size
        side = side[: L.side_size[1], : L.side_size[0]]
        camera = camera.copy()
        self._reports(camera)
        _label(camera, f"camera {self.camera}")
        side = np.ascontiguousarray(side).copy()
        _label(side, "side view")
        frame[BAR_H : BAR_H + cam_h, :cam_w] = camera
        frame[BAR_H : BAR_H + side.shape[0], cam_w : cam_w + side.shape[1]] = side
        self._bar(frame, t_s)
        return frame

    # -- parts ---------------------------------------------------------------------------
    def _bar(self, frame: np.ndarray, t_s: float) -> None:
        cv2.putText(frame, f"t = {t_s:6.2f} s", (10, 22), FONT, 0.62, LABEL, 1, cv2.LINE_AA)
        score = Score.of(self.cell.cubes).text()
        cv2.putText(frame, score, (150, 22), FONT, 0.5, LABEL, 1, cv2.LINE_AA)
        if self.view is None:
            return
        x = 10
        for sub in self.view.subsystems:
            name = self.view.behaviour(sub) or "-"
            names = list(self.view.subsystem(sub).behaviours)
            colour = behaviour_rgb(names.index(name)) if name in names else (120, 120, 120)
            text = f"{sub}: {name}"
            (tw, th), _ = cv2.getTextSize(text, FONT, 0.5, 1)
            cv2.rectangle(frame, (x, 31), (x + tw + 12, 51), colour, -1)
            cv2.putText(frame, text, (x + 6, 46), FONT, 0.5, (20, 20, 20), 1, cv2.LINE_AA)
            x += tw + 20

    def _reports(self, panel: np.ndarray) -> None:
        """What the receptors reported in this frame's tick, drawn on the camera panel."""
        view = self.view
        if view is None:
            return
        lines = []
        for r in self.reports:
            if not view.stepped(r.sub):
                continue
            written = view.written(r.sub, r.buffer)
            if written is None or written.t_ms != view.t_ms:
                lines.append(f"{r.sub}: nothing found")
                continue
            pose = written.values.get(r.pose)
            width = float(written.values.get(r.width, 0.0)) if r.width else 0.0
            if pose is not None:
                self._cube(panel, np.asarray(pose.rotation), np.asarray(pose.translation), width)
                lines.append(f"{r.sub}: cube" + (f", w {width * 1000:.1f} mm" if width > 0 else ""))
        for i, text in enumerate(lines):
            _tag(panel, text, (8, panel.shape[0] - 12 - 22 * i), REPORT)

    def _cube(self, panel: np.ndarray, R: np.ndarray, p: np.ndarray, width: float) -> None:
        """The reported cube's face nearest the camera and its x and y axes."""
        side = width if width > 0 else 0.03
        h = side / 2
        towards = -1.0 if R[2, 2] > 0 else 1.0  # the face whose normal points at the camera
        face = np.array(
            [[-h, -h, towards * h], [h, -h, towards * h], [h, h, towards * h], [-h, h, towards * h]]
        )
        corners = self._pixels(face @ R.T + p)
        centre = face.mean(axis=0)
        axes = self._pixels(
            np.array([centre, centre + [side, 0, 0], centre + [0, side, 0]]) @ R.T + p
        )
        if corners is None or axes is None:
            return
        cv2.polylines(panel, [corners], True, REPORT, 2, cv2.LINE_AA)
        cv2.line(panel, tuple(axes[0]), tuple(axes[1]), AXIS_X, 2, cv2.LINE_AA)
        cv2.line(panel, tuple(axes[0]), tuple(axes[2]), AXIS_Y, 2, cv2.LINE_AA)

    def _pixels(self, points: np.ndarray) -> np.ndarray | None:
        """Camera-frame points as pixels of the panel (int32), or None behind the camera."""
        if np.any(points[:, 2] <= 1e-6):
            return None
        u = points[:, 0] / points[:, 2] * self.K[0, 0] + self.K[0, 2]
        v = points[:, 1] / points[:, 2] * self.K[1, 1] + self.K[1, 2]
        scale = self.layout.scale
        uv = np.stack([(u - self.layout.crop[0]) * scale, v * scale], axis=1)
        return np.round(uv).astype(np.int32)


def _label(panel: np.ndarray, text: str) -> None:
    """A panel's name in its top-left corner, on a dark box."""
    (tw, th), _ = cv2.getTextSize(text, FONT, 0.5, 1)
    cv2.rectangle(panel, (0, 0), (tw + 14, th + 12), SHADE, -1)
    cv2.putText(panel, text, (7, th + 6), FONT, 0.5, LABEL, 1, cv2.LINE_AA)


def _tag(panel: np.ndarray, text: str, at: tuple[int, int], colour: tuple[int, int, int]) -> None:
    (tw, th), _ = cv2.getTextSize(text, FONT, 0.48, 1)
    x, y = at
    cv2.rectangle(panel, (x - 4, y - th - 5), (x + tw + 4, y + 5), SHADE, -1)
    cv2.putText(panel, text, (x, y), FONT, 0.48, colour, 1, cv2.LINE_AA)
