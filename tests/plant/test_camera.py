"""The camera: intrinsics match the rendered image, frames are plain RGB, faults are seeded."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from redcube.plant import CellConfig, Scenario

QUIET = Scenario.model_validate({"duration_s": 0.001})
POINTS = ([-0.25, 0.40, 0.20], [-0.33, 0.30, 0.15], [-0.15, 0.52, 0.25], [-0.40, 0.55, 0.11])


def _project(cell, point: np.ndarray) -> np.ndarray:
    centre, rot = cell.camera_pose()
    uvw = cell.camera_intrinsics() @ (rot.T @ (point - centre))
    return uvw[:2] / uvw[2]


def _find_marker(image: np.ndarray) -> np.ndarray:
    img = image.astype(int)
    mask = (img[:, :, 1] > 150) & (img[:, :, 0] < 100) & (img[:, :, 2] < 100)
    vs, us = np.nonzero(mask)
    assert len(us) > 10, "marker not seen"
    return np.array([us.mean(), vs.mean()])


@pytest.mark.parametrize("size", [(640, 480), (320, 240)])
def test_known_points_project_where_the_model_says(make_cell, size) -> None:
    config = CellConfig.model_validate({"camera": {"width": size[0], "height": size[1]}})
    cell = make_cell(QUIET, config)
    for point in POINTS:
        point = np.array(point)
        vis = p.createVisualShape(p.GEOM_SPHERE, radius=0.004, rgbaColor=[0, 1, 0, 1],
                                  physicsClientId=cell.client)
        marker = p.createMultiBody(0, -1, vis, point.tolist(), physicsClientId=cell.client)
        found = _find_marker(cell.read_camera())
        assert np.linalg.norm(found - _project(cell, point)) < 1.0, point
        p.removeBody(marker, physicsClientId=cell.client)


def test_intrinsics_and_pose_follow_the_config(make_cell) -> None:
    config = CellConfig.model_validate({"camera": {"width": 320, "height": 240, "fov_deg": 60}})
    cell = make_cell(QUIET, config)
    k = cell.camera_intrinsics()
    assert k[1, 1] == pytest.approx(120 / np.tan(np.radians(30)))
    assert k[0, 0] == k[1, 1]
    centre, rot = cell.camera_pose()
    assert np.allclose(rot.T @ rot, np.eye(3))
    assert np.allclose(rot[:, 2], [0, 0, -1])  # looks straight down
    assert np.allclose(rot[:, 1], [1, 0, 0])  # image rows run with the belt
    assert centre[2] - cell.config.belt.pose.xyz[2] == pytest.approx(0.45)


def test_frame_is_rgb_uint8_and_shows_belt_not_arm(make_cell) -> None:
    cell = make_cell(QUIET)
    image = cell.read_camera()
    assert image.shape == (480, 640, 3) and image.dtype == np.uint8
    for link in range(-1, p.getNumJoints(cell.arm.body, physicsClientId=cell.client)):
        p.changeVisualShape(
            cell.arm.body, link, rgbaColor=[1, 1, 1, 0], physicsClientId=cell.client
        )
    assert np.array_equal(image, cell.read_camera()), "the arm at home is in the camera's view"
    centre_row = image[240]
    assert centre_row[320].max() < 90  # the dark belt fills the centre


def test_dropout_and_noise_come_from_the_seed(make_cell) -> None:
    faults = {"noise_std": 5.0, "dropout": 0.3}
    faulty = Scenario.model_validate({"duration_s": 0.001, "camera": faults})
    config = CellConfig.model_validate({"camera": {"width": 64, "height": 48}})
    runs = []
    for _ in range(2):
        cell = make_cell(faulty, config)
        frames = [cell.read_camera() for _ in range(60)]
        runs.append(frames)
    lost = [f is None for f in runs[0]]
    assert lost == [f is None for f in runs[1]]
    assert 5 <= sum(lost) <= 35
    kept = [(a, b) for a, b in zip(*runs, strict=True) if a is not None]
    assert all(np.array_equal(a, b) for a, b in kept)
    assert not np.array_equal(kept[0][0], kept[1][0])  # noise differs frame to frame


def _footprint(cell, z: float) -> np.ndarray:
    """World points where the image corners' rays meet the plane at height z."""
    k_inv = np.linalg.inv(cell.camera_intrinsics())
    centre, rot = cell.camera_pose()
    w, h = cell.config.camera.width, cell.config.camera.height
    out = []
    for u, v in ((-0.5, -0.5), (w - 0.5, -0.5), (w - 0.5, h - 0.5), (-0.5, h - 0.5)):
        ray = rot @ (k_inv @ np.array([u, v, 1.0]))
        out.append(centre + ray * (z - centre[2]) / ray[2])
    return np.array(out)


def test_default_spacing_keeps_one_cube_in_view(make_cell) -> None:
    cell = make_cell(QUIET)
    spec = Scenario().cubes
    belt_top = cell.config.belt.pose.xyz[2]
    for z in (belt_top, belt_top + spec.max_size()):
        corners = _footprint(cell, z)
        extent = np.ptp([cell.belt.along(c) for c in corners])
        # two cubes are both (partly) visible only if their centres are closer than this
        assert extent + spec.max_size() < spec.spacing_m[0]
    corners = _footprint(cell, belt_top)
    across = [cell.belt.across(c) for c in corners]
    assert min(across) < -cell.config.belt.width / 2 and max(across) > cell.config.belt.width / 2
    along = [cell.belt.along(c) for c in corners]
    assert min(along) > 0.1  # cubes are spawned out of view and ride into it


def test_side_view_shows_the_cell_and_leaves_the_camera_alone(make_cell) -> None:
    cell = make_cell(QUIET)
    before = cell.read_camera()
    side = cell.render_side_view(240, 180)
    assert side.shape == (180, 240, 3) and side.dtype == np.uint8
    assert np.ptp(side.reshape(-1, 3), axis=0).max() > 100  # not a blank frame
    assert np.array_equal(before, cell.read_camera())  # the floor is hidden again
