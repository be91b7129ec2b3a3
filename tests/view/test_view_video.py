"""The video of the shared short run explains itself: its frames carry the time, each
subsystem's behaviour (the behaviour chip of c1 changes colour from Idle to Pick), the
score, r1,1's report drawn on the camera's panel when it reported, and a side view in
which a binned cube stays visible inside the container.

Frame k is the camera's frame at t = 40 k ms. In the short scenario (seed 14) the first
red cube comes into the camera's view at about 2.2 s, is picked until 2.8 s and released
over the container at about 4.3 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from redcube.plant import ConveyorCell
from redcube.plant.overlay import BAR_H, layout
from redcube.plant.video import SIDE_H, SIDE_W
from redcube.view.palette import behaviour_rgb

IDLE_FRAME, REPORT_FRAME, PICK_FRAME, BINNED_FRAME = 25, 57, 60, 140
"""t = 1.0 s (Idle, no cube in view), 2.28 s (r1,1 reports the cube), 2.4 s (Pick: the
gripper hides the cube), 5.6 s (the cube lies in the container)."""


@pytest.fixture(scope="module")
def frames(a1_run) -> dict:
    import imageio.v2 as imageio

    reader = imageio.get_reader(str(a1_run.video))
    wanted = {0, IDLE_FRAME, REPORT_FRAME, PICK_FRAME, BINNED_FRAME}
    out: dict = {"count": 0}
    try:
        for i, frame in enumerate(reader):
            out["count"] = i + 1
            if i in wanted:
                out[i] = np.asarray(frame)
    finally:
        reader.close()
    return out


@pytest.fixture(scope="module")
def cell_layout():
    with ConveyorCell() as cell:  # the spec's camera is the cell's default one
        yield cell, layout(cell, (SIDE_W, SIDE_H))


def test_one_frame_per_camera_frame_of_the_laid_out_size(a1_run, frames, cell_layout) -> None:
    _, L = cell_layout
    assert frames["count"] == 150
    assert frames[0].shape == (L.height, L.width, 3)
    assert L.height == BAR_H + SIDE_H and L.width % 16 == 0
    # the camera's panel is cropped to the belt: narrower than the image scaled whole
    assert L.camera_size[0] < 640 * SIDE_H / 480 * 0.75


def _chip(frame: np.ndarray) -> np.ndarray:
    """The mean colour of c1's behaviour chip (first in the bar), away from its text."""
    return frame[32:35, 12:40].reshape(-1, 3).mean(axis=0)


def test_the_behaviour_chip_shows_idle_then_pick(frames) -> None:
    idle, pick = _chip(frames[IDLE_FRAME]), _chip(frames[PICK_FRAME])
    assert np.abs(idle - behaviour_rgb(0)).max() < 25, idle  # Idle: c1's first behaviour
    assert np.abs(pick - behaviour_rgb(1)).max() < 25, pick  # Pick: its second
    assert np.abs(idle - pick).max() > 60


def test_the_time_in_the_bar_changes_from_frame_to_frame(frames) -> None:
    region = (slice(5, 28), slice(8, 140))
    assert (
        np.abs(
            frames[IDLE_FRAME][region].astype(int) - frames[PICK_FRAME][region].astype(int)
        ).max()
        > 100
    )


def _yellow(panel: np.ndarray) -> int:
    r, g, b = (panel[..., i].astype(int) for i in range(3))
    return int(np.count_nonzero((r > 200) & (g > 160) & (b < 90)))


def test_the_receptors_report_is_drawn_on_the_camera_panel(frames, cell_layout) -> None:
    _, L = cell_layout
    cam_w = L.camera_size[0]
    above_tags = slice(BAR_H + 30, BAR_H + SIDE_H - 40)  # below the label, above the tags
    reported = _yellow(frames[REPORT_FRAME][above_tags, :cam_w])
    nothing = _yellow(frames[IDLE_FRAME][above_tags, :cam_w])
    assert reported > 80 and nothing == 0, (reported, nothing)


def _red_in_container(frame: np.ndarray, cell, L) -> int:
    """Red pixels of the side view inside the container's outline as the side view sees it
    (the convex hull of its inside's corners, floor and rim)."""
    import cv2

    from redcube.plant.camera import side_projection

    box = cell.config.container
    hx, hy = box.inner_size[0] / 2, box.inner_size[1] / 2
    origin, rotation = np.array(box.pose.xyz), box.pose.rotation()
    corners = np.array(
        [
            origin + rotation @ np.array([sx * hx, sy * hy, z])
            for sx in (-1, 1)
            for sy in (-1, 1)
            for z in (0.0, box.wall_height)
        ]
    )
    projection = side_projection(SIDE_W, SIDE_H)
    uv = projection.eye_to_pixels(projection.to_eye(corners))
    hull = cv2.convexHull(np.round(uv).astype(np.int32))
    mask = np.zeros((SIDE_H, SIDE_W), dtype=np.uint8)
    cv2.fillPoly(mask, [hull], 1)
    cam_w = L.camera_size[0]
    side = frame[BAR_H : BAR_H + SIDE_H, cam_w : cam_w + SIDE_W].astype(int)
    red = (side[..., 0] > 140) & (side[..., 1] < 80) & (side[..., 2] < 80)
    return int(np.count_nonzero(red & (mask > 0)))


def test_a_binned_cube_stays_visible_in_the_side_view(a1_run, frames, cell_layout) -> None:
    cell, L = cell_layout
    cube = next(c for c in a1_run.report["plant"]["cubes"] if c["target"])
    assert cube["outcome"] == "binned" and cube["t_release_s"] < BINNED_FRAME * 0.04
    before = _red_in_container(frames[IDLE_FRAME], cell, L)
    after = _red_in_container(frames[BINNED_FRAME], cell, L)
    assert before == 0 and after > 40, (before, after)


def test_the_score_in_the_bar_counts_the_binned_cube(frames) -> None:
    """The bar's score line differs once the cube is binned ('1 binned' for '0 binned')."""
    region = (slice(5, 28), slice(150, 420))
    assert (
        np.abs(
            frames[PICK_FRAME][region].astype(int) - frames[BINNED_FRAME][region].astype(int)
        ).max()
        > 100
    )
