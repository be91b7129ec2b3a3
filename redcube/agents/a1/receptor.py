"""Block of the virtual receptor r1,1: the red cube's pose and width from one camera image.

The camera is a pinhole with square pixels looking down at the belt; its pose `T_0_C` in
frame 0 and the belt's height are parameters, so the image alone gives a metric pose: the
cube's top face is a square of side s lying at height belt + s, which fixes s (see
`vision.solve_size`). The defaults are the conveyor cell's camera and belt.

With no red cube in view the block writes `found = False`, the identity pose and width 0;
the spec only sends to c1 when `found`, so c1's buffer is then not new. With several, it
reports the one farthest downstream: it leaves the arm's reach first.

`same_image` tells a frame that is the previous one again, byte for byte (a stalled camera
sends its last frame again): measuring it would report the cube where it was, at a newer
time, and the track would take the cube to have stopped.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np
import pinocchio as pin

from redcube.agents.a1.vision import (
    PinholeCamera,
    RedRange,
    find_blobs,
    measure_face,
    solve_size,
    top_face,
)
from redcube.blocks import transition_block
from redcube.spec.types import pose_from_yaml

CELL_CAMERA_POSE = MappingProxyType(
    {"xyz": (-0.25, 0.40, 0.55), "rpy": (math.pi, 0.0, math.pi / 2)}
)
"""The cell's camera, 0.45 m above the belt looking straight down; image rows run along
the belt (+x of frame 0 is down the image), image columns along +y."""
TINY_RENDERER_OFFSET_PX = (0.5, -0.5)
"""Principal point minus the image centre ((W-1)/2, (H-1)/2), measured on PyBullet's
TinyRenderer frames (it samples pixels at integer window coordinates and flips rows)."""


def camera_pose(value: Any) -> pin.SE3:
    """`T_0_C` as given: a pinocchio.SE3, 'identity', or the spec's {xyz, rpy | rpy_deg | quat}."""
    if isinstance(value, pin.SE3):
        return value
    if isinstance(value, Mapping):
        value = {k: list(v) if isinstance(v, Sequence) and not isinstance(v, str) else v
                 for k, v in value.items()}
    return pose_from_yaml(value)


def cube_pose_in_camera(X_0C: pin.SE3, centre_0: np.ndarray, yaw: float) -> pin.SE3:
    """Pose of a cube centred at `centre_0` (frame 0), z up, turned by `yaw` about z,
    expressed in the camera frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    R_0G = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return X_0C.actInv(pin.SE3(R_0G, np.asarray(centre_0, dtype=float)))


def _check_image(image: Any, width: int, height: int) -> np.ndarray:
    array = np.asarray(image)
    if array.dtype != np.uint8 or array.shape != (height, width, 3):
        raise ValueError(f"image must be uint8 of shape ({height}, {width}, 3) as the camera "
                         f"parameters say; got {array.dtype} {array.shape}")
    return np.ascontiguousarray(array)


@transition_block(
    reads={"image": "image", "previous": "int"},
    writes={"digest": "int", "fresh": "bool"},
    latex=r"fresh = \left(\mathrm{crc}({}^{C}I_{RGB}) \neq \mathrm{crc}_{prev}\right)",
)
def same_image(image: np.ndarray, previous: int) -> dict[str, object]:
    """The image's CRC-32 (`digest`), and whether it differs from the previous image's
    (`fresh`). Two frames of a live camera are never byte for byte the same while anything in
    view moves or the sensor has noise; a frozen camera's are. A still, noise-free scene also
    gives the same bytes again: such a frame carries no news either."""
    digest = zlib.crc32(np.ascontiguousarray(image).data)
    return {"digest": int(digest), "fresh": bool(digest != previous)}


@transition_block(
    reads={"image": "image"},
    writes={"found": "bool", "T_CG": "pose", "w": "float"},
    params=("width", "height", "fov_deg", "principal_offset_px", "T_0_C", "belt_height",
            "belt_direction", "hue_max_low", "hue_min_high", "s_min", "v_min", "top_ratio",
            "min_area_px", "border_margin_px", "size_range_m", "belt_centre", "belt_half_width"),
    latex=r"\left({}^{C}_{G}T_c,\ w\right) = \mathcal{V}\left({}^{C}I_{RGB};\ "
          r"{}^{0}T_{C},\ z_{belt}\right)",
)
def measure_red_cube(
    image: np.ndarray,
    width: int = 640,
    height: int = 480,
    fov_deg: float = 45.0,
    principal_offset_px: Sequence[float] = TINY_RENDERER_OFFSET_PX,
    T_0_C: Any = CELL_CAMERA_POSE,
    belt_height: float = 0.10,
    belt_direction: Sequence[float] = (1.0, 0.0, 0.0),
    hue_max_low: int = 8,
    hue_min_high: int = 172,
    s_min: int = 120,
    v_min: int = 60,
    top_ratio: float = 0.91,
    min_area_px: float = 150.0,
    border_margin_px: int = 2,
    size_range_m: Sequence[float] = (0.01, 0.08),
    belt_centre: Sequence[float] = (-0.10, 0.40),
    belt_half_width: float = math.inf,
) -> dict[str, Any]:
    """The red cube the arm should take next: its pose in the camera frame and its width.

    `T_CG` is the cube's centre with z up and its yaw about frame 0's z folded into
    [-45°, 45°); `w` its edge length (m). The downstream-most red cube wins; none gives
    found False, the identity and 0.0.

    Camera: `width` x `height` pixels, vertical field of view `fov_deg` (degrees), square
    pixels, principal point = image centre + `principal_offset_px`; `T_0_C` its optical
    frame in frame 0 (OpenCV axes). Belt: top surface at z = `belt_height` (m), running
    along `belt_direction` (frame 0; the cell's belt runs along +x). Red: H in
    [0, `hue_max_low`] or [`hue_min_high`, 180], S >= `s_min`, V >= `v_min` (OpenCV
    scale). Top face: pixels at least `top_ratio` times the blob's bright level. Blobs
    under `min_area_px` (full-size pixels), within `border_margin_px` of the border, or
    giving a width outside `size_range_m` (m) are not cubes to report, nor is a cube whose
    centre lies farther than `belt_half_width` (m) from the belt's centre line (through
    `belt_centre`, x and y in frame 0, along `belt_direction`): its centre is past the belt's
    edge, so it does not ride the belt (it fell off, or lies beside it), and reaching for it
    can take the arm to the end of its reach.
    """
    frame = _check_image(image, width, height)
    X_0C = camera_pose(T_0_C)
    camera = PinholeCamera.from_fov(width, height, fov_deg, tuple(principal_offset_px),
                                    X_0C.rotation, X_0C.translation)
    red = RedRange(hue_max_low, hue_min_high, s_min, v_min)
    cubes = red_cubes(frame, camera, red, belt_height, top_ratio, min_area_px,
                      border_margin_px, (float(size_range_m[0]), float(size_range_m[1])))
    direction = np.asarray(belt_direction, dtype=float)[:2]
    direction = direction / np.linalg.norm(direction)
    cubes = [cube for cube in cubes
             if _off_centre_line(cube[0][:2], belt_centre, direction) <= belt_half_width]
    if not cubes:
        return {"found": False, "T_CG": pin.SE3.Identity(), "w": 0.0}
    centre, yaw, size = max(cubes, key=lambda cube: float(direction @ cube[0][:2]))
    return {"found": True, "T_CG": cube_pose_in_camera(X_0C, centre, yaw), "w": size}


def _off_centre_line(xy: np.ndarray, centre: Sequence[float], direction: np.ndarray) -> float:
    """Distance (m) of the point `xy` from the line through `centre` along unit `direction`."""
    dx, dy = float(xy[0]) - float(centre[0]), float(xy[1]) - float(centre[1])
    return abs(direction[0] * dy - direction[1] * dx)


def red_cubes(
    frame: np.ndarray,
    camera: PinholeCamera,
    red: RedRange,
    belt_height: float,
    top_ratio: float,
    min_area_px: float,
    border_margin_px: int,
    size_range_m: tuple[float, float],
) -> list[tuple[np.ndarray, float, float]]:
    """Every red cube wholly in view: (centre in frame 0, yaw in [-pi/4, pi/4), size)."""
    homography = camera.plane_homography(belt_height)
    cubes = []
    for box in find_blobs(frame, red, min_area_px, border_margin_px):
        face_pixels = top_face(frame, box, red, top_ratio)
        face = measure_face(*face_pixels, homography) if face_pixels else None
        if face is None:
            continue
        size, top_xy = solve_size(face, belt_height, camera.C_0, belt_height)
        if size_range_m[0] <= size <= size_range_m[1]:
            centre = np.array([top_xy[0], top_xy[1], belt_height + size / 2])
            cubes.append((centre, face.yaw, size))
    return cubes
