"""The virtual receptor's block on frames rendered by the cell's camera.

Tolerances are the task's: 2 mm on the cube's centre, 2° on its yaw (modulo 90°) and 2 mm
on its width, with and without pixel noise. The camera is the cell's (see conftest).
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from redcube.agents.a1.receptor import CELL_CAMERA_POSE, camera_pose, measure_red_cube
from redcube.agents.a1.vision import (
    PinholeCamera,
    PlaneFace,
    back_project,
    normalise_yaw,
    plane_moments,
    solve_size,
)
from redcube.blocks import declaration
from redcube.plant import CellConfig
from tests.agents.conftest import Cube

POS_MM, YAW_DEG, SIZE_MM = 2.0, 2.0, 2.0
SIZES = (0.03, 0.045, 0.06)
YAWS = (0.0, 20.0, 44.0, 60.0, 89.0)
LATERALS = (-0.05, 0.0, 0.05)
ALONG = (-0.32, -0.25, -0.18)
"""Centre x of the cubes: upstream part of the view, under the camera, downstream part."""
BELT_Y = 0.40
OTHER_COLOURS = {
    "green": (0.10, 0.70, 0.20),
    "blue": (0.10, 0.25, 0.85),
    "yellow": (0.90, 0.85, 0.10),
    "orange": (1.0, 0.5, 0.0),
    "magenta": (0.9, 0.1, 0.8),
    "pink": (1.0, 0.6, 0.7),
    "orange_scenario": (0.95, 0.45, 0.05),
    "magenta_scenario": (0.80, 0.10, 0.70),
    "pink_scenario": (0.95, 0.55, 0.65),
}


def errors(scene, out: dict, cube: Cube) -> tuple[float, float, float]:
    """Position (mm), yaw modulo 90° (deg) and width (mm) errors of a measurement."""
    X_0G = scene.X_0C * out["T_CG"]
    truth = np.array([cube.x, cube.y, scene.belt_height + cube.size / 2])
    pos = float(np.linalg.norm(X_0G.translation - truth)) * 1000
    yaw = math.degrees(math.atan2(X_0G.rotation[1, 0], X_0G.rotation[0, 0]))
    yaw_err = (yaw - cube.yaw_deg + 45.0) % 90.0 - 45.0
    return pos, yaw_err, (out["w"] - cube.size) * 1000


def check_measures(scene, cube: Cube, out: dict) -> None:
    assert out["found"], cube
    pos, yaw_err, size_err = errors(scene, out, cube)
    assert pos <= POS_MM and abs(yaw_err) <= YAW_DEG and abs(size_err) <= SIZE_MM, (
        f"{cube}: position {pos:.2f} mm, yaw {yaw_err:.2f}°, size {size_err:.2f} mm"
    )
    R_0G = (scene.X_0C * out["T_CG"]).rotation
    assert np.allclose(R_0G[:, 2], [0.0, 0.0, 1.0], atol=1e-9), "the cube's z must be world up"
    yaw = math.atan2(R_0G[1, 0], R_0G[0, 0])
    assert -math.pi / 4 <= yaw < math.pi / 4 + 1e-12


# -- the block's declaration and defaults ------------------------------------------------------


def test_declaration_reads_the_image_and_writes_found_pose_width() -> None:
    decl = declaration(measure_red_cube)
    assert decl is not None
    assert {k: v.kind for k, v in decl.reads.items()} == {"image": "image"}
    writes = {k: v.kind for k, v in decl.writes.items()}
    assert writes == {"found": "bool", "T_CG": "pose", "w": "float"}
    camera_and_belt = {"width", "height", "fov_deg", "T_0_C", "belt_height", "belt_direction"}
    assert camera_and_belt <= set(decl.params)


def test_defaults_are_the_cells_camera_and_belt() -> None:
    config = CellConfig()
    params = declaration(measure_red_cube).params
    cam = config.camera
    assert (params["width"], params["height"]) == (cam.width, cam.height)
    assert params["fov_deg"] == cam.fov_deg
    X_0C = camera_pose(params["T_0_C"])
    assert np.allclose(X_0C.translation, cam.pose.xyz)
    assert np.allclose(X_0C.rotation, cam.pose.rotation())
    assert params["belt_height"] == config.belt.pose.xyz[2]
    assert np.allclose(params["belt_centre"], config.belt.pose.xyz[:2])
    yaw = config.belt.pose.rpy[2]
    assert np.allclose(params["belt_direction"], [math.cos(yaw), math.sin(yaw), 0.0])


def test_camera_model_projects_where_the_renderer_draws(scene) -> None:
    """The principal point and focal length agree with TinyRenderer to a fraction of a pixel."""
    X_0C = scene.X_0C
    camera = PinholeCamera.from_fov(640, 480, 45.0, (0.5, -0.5), X_0C.rotation, X_0C.translation)
    for x, y in ((-0.25, 0.40), (-0.33, 0.32), (-0.17, 0.50)):
        cube = Cube(0.05, x, y, rgb=(0.0, 1.0, 0.0))
        image = scene.render([cube]).astype(int)
        face = (image[:, :, 1] > 0.93 * image[:, :, 1].max()) & (image[:, :, 0] < 60)
        vs, us = np.nonzero(face)
        top_centre = camera.project(np.array([x, y, scene.belt_height + cube.size]))[0]
        assert np.linalg.norm([us.mean() - top_centre[0], vs.mean() - top_centre[1]]) < 0.3


def test_image_of_the_wrong_shape_is_refused() -> None:
    with pytest.raises(ValueError, match="shape"):
        measure_red_cube(np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        measure_red_cube(np.zeros((480, 640, 3), np.float32))


# -- accuracy on rendered frames ---------------------------------------------------------------


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("yaw", YAWS)
def test_pose_and_width_within_tolerance(scene, size: float, yaw: float) -> None:
    for i, lateral in enumerate(LATERALS):
        cube = Cube(size, ALONG[(i + YAWS.index(yaw)) % 3], BELT_Y + lateral, yaw)
        check_measures(scene, cube, measure_red_cube(scene.render([cube])))


def test_random_cubes_within_tolerance(scene) -> None:
    rng = np.random.default_rng(7)
    for _ in range(12):
        size = float(rng.uniform(0.03, 0.06))
        x, lateral = float(rng.uniform(-0.33, -0.17)), float(rng.uniform(-0.05, 0.05))
        cube = Cube(size, x, BELT_Y + lateral, float(rng.uniform(0.0, 90.0)))
        check_measures(scene, cube, measure_red_cube(scene.render([cube])))


@pytest.mark.parametrize("size", SIZES)
def test_pixel_noise_keeps_within_tolerance(noisy_scene, size: float) -> None:
    for i, yaw in enumerate(YAWS):
        cube = Cube(size, ALONG[i % 3], BELT_Y + LATERALS[(i + 1) % 3], yaw)
        check_measures(noisy_scene, cube, measure_red_cube(noisy_scene.render([cube])))


def test_camera_pose_given_as_yaml_or_se3_gives_the_same_answer(scene) -> None:
    cube = Cube(0.045, -0.22, 0.43, 33.0)
    image = scene.render([cube])
    default = measure_red_cube(image)
    yaml_pose = {"xyz": [-0.25, 0.40, 0.55], "rpy_deg": [180, 0, 90]}
    in_degrees = measure_red_cube(image, T_0_C=yaml_pose)
    as_se3 = measure_red_cube(image, T_0_C=camera_pose(CELL_CAMERA_POSE))
    for other in (in_degrees, as_se3):
        assert other["found"] and other["w"] == pytest.approx(default["w"], abs=1e-9)
        assert np.allclose(other["T_CG"].homogeneous, default["T_CG"].homogeneous, atol=1e-9)


# -- what must not be reported -----------------------------------------------------------------


def test_empty_belt_is_not_found(scene, noisy_scene) -> None:
    for s in (scene, noisy_scene):
        out = measure_red_cube(s.render([]))
        assert out["found"] is False and out["w"] == 0.0
        assert np.allclose(out["T_CG"].homogeneous, np.eye(4))


@pytest.mark.parametrize("colour", sorted(OTHER_COLOURS))
def test_other_colours_are_never_reported(scene, noisy_scene, colour: str) -> None:
    rgb = OTHER_COLOURS[colour]
    for s in (scene, noisy_scene):
        cubes = [Cube(0.06, -0.31, 0.36, 10.0, rgb), Cube(0.03, -0.25, 0.40, 45.0, rgb),
                 Cube(0.045, -0.18, 0.45, 70.0, rgb)]
        assert not measure_red_cube(s.render(cubes))["found"], colour


def test_red_cube_among_distractors_is_measured(noisy_scene) -> None:
    red = Cube(0.045, -0.25, 0.40, 25.0)
    others = [Cube(0.05, -0.33, 0.36, 0.0, OTHER_COLOURS["orange"]),
              Cube(0.05, -0.17, 0.44, 0.0, OTHER_COLOURS["magenta"]),
              Cube(0.05, -0.32, 0.46, 0.0, OTHER_COLOURS["pink"])]
    check_measures(noisy_scene, red, measure_red_cube(noisy_scene.render([red, *others])))


@pytest.mark.parametrize("inside, cut", [
    (Cube(0.045, -0.37, 0.40, 30.0), Cube(0.045, -0.41, 0.40, 30.0)),  # top border (upstream)
    (Cube(0.045, -0.13, 0.40, 30.0), Cube(0.045, -0.09, 0.40, 30.0)),  # bottom border
    (Cube(0.045, -0.25, 0.58, 0.0), Cube(0.045, -0.25, 0.62, 0.0)),  # right border
])
def test_cube_cut_by_the_image_border_is_not_reported(scene, inside: Cube, cut: Cube) -> None:
    check_measures(scene, inside, measure_red_cube(scene.render([inside])))
    assert not measure_red_cube(scene.render([cut]))["found"]


def test_tiny_red_blob_is_not_reported(scene) -> None:
    assert not measure_red_cube(scene.render([Cube(0.006, -0.25, 0.40)]))["found"]


def test_partly_hidden_cube_is_skipped_for_a_whole_one(scene) -> None:
    """A gripper-like grey plate over half a top face: that face is not a square any more."""
    hidden, whole = Cube(0.05, -0.18, 0.40, 0.0), Cube(0.04, -0.30, 0.42, 15.0)
    plate = ((0.03, 0.05, 0.003), (-0.18 + 0.03, 0.40, 0.10 + 0.05 + 0.03))
    assert measure_red_cube(scene.render([hidden]))["found"]
    out = measure_red_cube(scene.render([hidden, whole], occluders=[plate]))
    check_measures(scene, whole, out)
    assert not measure_red_cube(scene.render([hidden], occluders=[plate]))["found"]


# -- several red cubes -----------------------------------------------------------------------


def test_the_downstream_cube_is_reported(scene) -> None:
    """The belt runs along +x of frame 0 (CellConfig: belt yaw 0), so larger x is downstream."""
    upstream, downstream = Cube(0.06, -0.31, 0.44, 10.0), Cube(0.03, -0.20, 0.37, 50.0)
    image = scene.render([upstream, downstream])
    check_measures(scene, downstream, measure_red_cube(image))
    check_measures(scene, upstream, measure_red_cube(image, belt_direction=[-1.0, 0.0, 0.0]))


def test_a_cube_past_the_belts_edge_is_not_reported(scene) -> None:
    """The cell's belt is 0.24 m wide about y = 0.40: a cube centred 0.15 m off that line
    lies beside the belt, however far downstream; the one on the belt is reported."""
    on_belt, beside = Cube(0.045, -0.31, 0.44, 10.0), Cube(0.045, -0.18, BELT_Y + 0.15, 0.0)
    image = scene.render([on_belt, beside])
    check_measures(scene, beside, measure_red_cube(image))  # no belt width: the downstream one
    belt = {"belt_centre": [-0.10, BELT_Y], "belt_half_width": 0.12}
    check_measures(scene, on_belt, measure_red_cube(image, **belt))
    assert not measure_red_cube(scene.render([beside]), **belt)["found"]
    other_side = Cube(0.045, -0.25, BELT_Y - 0.15, 0.0)
    assert measure_red_cube(scene.render([other_side]))["found"]
    assert not measure_red_cube(scene.render([other_side]), **belt)["found"]


# -- geometry helpers --------------------------------------------------------------------------


@given(st.floats(-20.0, 20.0))
def test_yaw_is_folded_into_a_quarter_turn(angle: float) -> None:
    folded = normalise_yaw(angle)
    assert -math.pi / 4 <= folded < math.pi / 4
    turns = (angle - folded) / (math.pi / 2)
    assert abs(turns - round(turns)) < 1e-9


def _tilted_camera(roll: float, pitch: float, yaw: float, height: float) -> PinholeCamera:
    R_0C = pin.rpy.rpyToMatrix(math.pi + roll, pitch, yaw)
    return PinholeCamera.from_fov(640, 480, 45.0, (0.5, -0.5), R_0C, np.array([0.1, -0.2, height]))


@settings(max_examples=50, deadline=None)
@given(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4), st.floats(-3.1, 3.1), st.floats(0.3, 1.0),
       st.floats(0.0, 0.2), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_back_projection_inverts_projection(roll, pitch, yaw, height, z, dx, dy) -> None:
    camera = _tilted_camera(roll, pitch, yaw, height)
    nadir = camera.C_0 + camera.R_0C[:, 2] * (z - height) / camera.R_0C[2, 2]
    point = np.array([nadir[0] + dx, nadir[1] + dy, z])
    (u, v), = camera.project(point)
    x, y, footprint = back_project(camera.plane_homography(z), np.array([u]), np.array([v]))
    assert np.allclose([x[0], y[0]], point[:2], atol=1e-9)
    step = 1e-3
    xs, ys, _ = back_project(camera.plane_homography(z), np.array([u, u + step, u]),
                             np.array([v, v, v + step]))
    jacobian = np.array([[xs[1] - xs[0], xs[2] - xs[0]], [ys[1] - ys[0], ys[2] - ys[0]]]) / step
    assert footprint[0] == pytest.approx(abs(np.linalg.det(jacobian)), rel=1e-4)


@settings(max_examples=30, deadline=None)
@given(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4), st.floats(-3.1, 3.1), st.floats(0.3, 1.0),
       st.floats(0.0, 1.5), st.floats(0.03, 0.06))
def test_plane_moments_match_pixel_by_pixel_sums(roll, pitch, yaw, height, turn, size) -> None:
    """The second-order expansion against the exact per-pixel footprints, tilted cameras."""
    belt = 0.1
    camera = _tilted_camera(roll, pitch, yaw, height)
    axis_hit = camera.C_0 + camera.R_0C[:, 2] * (belt - height) / camera.R_0C[2, 2]
    c, s = math.cos(turn) * size / 2, math.sin(turn) * size / 2
    corners = axis_hit + np.array([[c, s, 0.0], [-s, c, 0.0], [-c, -s, 0.0], [s, -c, 0.0]])
    filled = np.zeros((480, 640), np.uint8)
    cv2.fillConvexPoly(filled, np.round(camera.project(corners)).astype(np.int32), 1)
    homography = camera.plane_homography(belt)
    vs, us = np.nonzero(filled)
    x, y, footprint = back_project(homography, us.astype(float), vs.astype(float))
    area, centroid = plane_moments(filled, (0, 0), homography)
    assert area == pytest.approx(footprint.sum(), rel=1e-4)
    exact = np.array([footprint @ x, footprint @ y]) / footprint.sum()
    assert np.allclose(centroid, exact, atol=1e-5)  # 10 µm: third-order terms


@given(st.floats(0.005, 0.08), st.floats(0.3, 1.0), st.floats(-0.2, 0.2), st.floats(-0.2, 0.2),
       st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_size_and_centre_solve_the_top_face_height(s, height, cx, cy, fx, fy) -> None:
    """A top face of side s at belt + s, seen on the belt plane, gives back s and its centre."""
    belt = 0.1
    camera_centre = np.array([cx, cy, belt + height])
    assume(height > 1.5 * s)
    scale = height / (height - s)  # top-face lengths appear this much larger on the belt plane
    face_centre = np.array([cx + fx, cy + fy])
    nadir = camera_centre[:2]
    seen = PlaneFace((s * scale) ** 2, nadir + scale * (face_centre - nadir), 0.0)
    size, centre = solve_size(seen, belt, camera_centre, belt)
    assert size == pytest.approx(s, rel=1e-9)
    assert np.allclose(centre, face_centre, atol=1e-12)


def test_same_image_tells_a_frame_repeated_byte_for_byte():
    from redcube.agents.a1.receptor import same_image

    image = np.zeros((48, 64, 3), dtype=np.uint8)
    image[10:20, 10:20] = (200, 30, 30)
    first = same_image(image=image, previous=-1)
    assert first["fresh"]
    again = same_image(image=image.copy(), previous=first["digest"])
    assert not again["fresh"] and again["digest"] == first["digest"]
    moved = np.roll(image, 1, axis=0)
    assert same_image(image=moved, previous=first["digest"])["fresh"]
