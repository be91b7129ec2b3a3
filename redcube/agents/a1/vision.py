"""Red-cube vision for the virtual receptor r1,1: segmentation and top-face measurement.

The steps, and why each is there (figures measured on the cell's TinyRenderer frames):

1. *Detection* runs at half resolution (2x2 area average, then a 3x3 Gaussian): it halves
   Gaussian pixel noise and costs a quarter of the full-size pass. A pixel is red when its
   hue is near 0 or near 180 on OpenCV's 0–180 scale (red wraps around) and it is
   saturated and bright enough: that keeps orange, magenta and pink out. Blobs that touch
   the image border are cut cubes (their sizes come out 14–16 mm wrong) and are dropped.
2. The *top face* is isolated in each blob at full resolution by brightness: with the
   cell's light from above, the top face of a cube is uniformly lit and every visible side
   face is at most 0.83 of its brightness (0.64–0.83 measured over yaws, positions and
   shades of red). A whole-blob fit would be biased by the side faces (about 5 mm).
3. The face is carried onto a horizontal plane by the image-to-plane homography, which
   removes the perspective of any camera pose: its area and centroid from the pixel
   moments, its outline point by point. Pixel counts give an unbiased area (the renderer
   fills a pixel when its centre is inside a triangle), so the side length comes from the
   area, and the yaw from straight-line fits to the four edges of the outline.
4. Intersections of a pixel ray with parallel horizontal planes are related by a scaling
   about the camera's nadir, so measuring once on the belt plane and scaling gives the
   face at height belt + s; requiring its side to be s gives s in closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

DETECT_SCALE = 2
"""Detection works on an image this many times smaller in each direction."""
ROI_PAD_PX = 6
"""Margin around a detected blob's box for the full-resolution measurement."""
EDGE_CENTRE_SHARE = 0.85
"""Share of each edge (about its middle) used for the edge fits: the median and the
opening round the corners by a pixel or two. With noise of std 10 the worst yaw error
was 1.3° using 0.7 of each edge, 1.04° using 0.85, 1.03° using 0.95."""
MIN_FILL = 0.8
MAX_ASPECT = 1.3
"""A top face must fill its bounding rectangle and be nearly square: anything else is a
cube partly hidden (by the gripper, by another cube) or two red cubes touching."""
MEDIAN_KSIZE = 3
"""Median filter of the brightness before the top-face threshold: it removes pixel noise
and keeps straight edges where they are, where a Gaussian blur followed by a threshold
between unequal levels moves them (a 5x5 Gaussian put widths up to 1.9 mm off). A 5x5
median was no more accurate with noise of std 10 or 15 and costs nine times as much."""
_KERNEL3 = cv2.getStructuringElement(cv2.MORPH_RECT, (3, 3))


@dataclass(frozen=True)
class RedRange:
    """Which HSV pixels (OpenCV scale: H 0–180, S and V 0–255) count as red."""

    hue_max_low: int = 8
    hue_min_high: int = 172
    s_min: int = 120
    v_min: int = 60

    def mask(self, rgb: np.ndarray) -> np.ndarray:
        """Binary mask (0/255) of the red pixels of an RGB uint8 image."""
        return self.mask_hsv(cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV))

    def mask_hsv(self, hsv: np.ndarray) -> np.ndarray:
        """Binary mask (0/255) of the red pixels of an HSV uint8 image (OpenCV scale)."""
        low = cv2.inRange(hsv, (0, self.s_min, self.v_min), (self.hue_max_low, 255, 255))
        high = cv2.inRange(hsv, (self.hue_min_high, self.s_min, self.v_min), (180, 255, 255))
        return cv2.bitwise_or(low, high)


@dataclass(frozen=True)
class PinholeCamera:
    """A pinhole camera posed in frame 0: intrinsics `K` (pixels) and its optical frame
    (rotation `R_0C`, columns x right, y down, z forward; centre `C_0`, metres)."""

    K: np.ndarray
    R_0C: np.ndarray
    C_0: np.ndarray

    @classmethod
    def from_fov(
        cls,
        width: int,
        height: int,
        fov_deg: float,
        principal_offset_px: tuple[float, float],
        R_0C: np.ndarray,
        C_0: np.ndarray,
    ) -> PinholeCamera:
        """Square pixels, vertical field of view `fov_deg`; the principal point is the image
        centre ((W-1)/2, (H-1)/2) moved by `principal_offset_px`."""
        f = (height / 2) / math.tan(math.radians(fov_deg) / 2)
        cx = (width - 1) / 2 + principal_offset_px[0]
        cy = (height - 1) / 2 + principal_offset_px[1]
        K = np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])
        return cls(K, np.asarray(R_0C, dtype=float), np.asarray(C_0, dtype=float))

    def project(self, points_0: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of points (N, 3) given in frame 0."""
        uvw = (self.K @ (self.R_0C.T @ (np.atleast_2d(points_0) - self.C_0).T)).T
        return uvw[:, :2] / uvw[:, 2:]

    def plane_homography(self, z: float) -> np.ndarray:
        """The 3x3 map from homogeneous pixels to homogeneous (x, y, 1) on the plane
        z = `z` of frame 0; its third row gives 1 / depth, positive in front of the camera."""
        to_image = self.K @ self.R_0C.T @ np.column_stack(
            ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], np.array([0.0, 0.0, z]) - self.C_0)
        )
        return np.linalg.inv(to_image)


@dataclass(frozen=True)
class PlaneFace:
    """A top face measured on the reference plane: area (m²), centroid (x, y in frame 0,
    metres) and the yaw of its edges about frame 0's z axis (rad, in [-pi/4, pi/4))."""

    area: float
    centroid: np.ndarray
    yaw: float


def normalise_yaw(angle: float) -> float:
    """An angle folded into [-pi/4, pi/4): a square looks the same every 90 degrees."""
    quarter = math.pi / 2
    return (angle + quarter / 2) % quarter - quarter / 2


def find_blobs(
    image: np.ndarray, red: RedRange, min_area_px: float, border_margin_px: int
) -> list[tuple[int, int, int, int]]:
    """Boxes (x0, y0, x1, y1; full-size pixels, exclusive end) of red blobs that are big
    enough and lie wholly inside the image, at least `border_margin_px` from its edges."""
    h, w = image.shape[:2]
    small = cv2.resize(image, (w // DETECT_SCALE, h // DETECT_SCALE), interpolation=cv2.INTER_AREA)
    mask = red.mask(cv2.GaussianBlur(small, (3, 3), 0))
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, _KERNEL3)
    # External contours: 15 times cheaper here than connected-component statistics.
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    margin = math.ceil(max(border_margin_px, 1) / DETECT_SCALE)
    sh, sw = mask.shape
    s = DETECT_SCALE
    boxes = []
    for contour in contours:
        x, y, bw, bh = cv2.boundingRect(contour)
        if cv2.contourArea(contour) * s * s < min_area_px:
            continue
        if x < margin or y < margin or x + bw > sw - margin or y + bh > sh - margin:
            continue
        boxes.append((x * s, y * s, (x + bw) * s, (y + bh) * s))
    return boxes


def top_face(
    image: np.ndarray, box: tuple[int, int, int, int], red: RedRange, top_ratio: float
) -> tuple[np.ndarray, np.ndarray, tuple[int, int]] | None:
    """The top face in one blob's box: its filled mask (uint8 0/1), its outer contour
    (N, 2) and the mask's offset (x0, y0) in the image; None when no face is found.

    The face is the largest connected set of red pixels at least `top_ratio` times as
    bright as the blob's upper-quartile brightness (the top face is always most of a blob).
    """
    h, w = image.shape[:2]
    x0, y0 = max(box[0] - ROI_PAD_PX, 0), max(box[1] - ROI_PAD_PX, 0)
    x1, y1 = min(box[2] + ROI_PAD_PX, w), min(box[3] + ROI_PAD_PX, h)
    hsv = cv2.cvtColor(image[y0:y1, x0:x1], cv2.COLOR_RGB2HSV)
    redness = cv2.dilate(red.mask_hsv(hsv), _KERNEL3)
    value = cv2.medianBlur(cv2.extractChannel(hsv, 2), MEDIAN_KSIZE)
    level = upper_quartile(value, redness)
    if level is None:
        return None
    bright = cv2.inRange(value, math.ceil(top_ratio * level), 255)
    bright = cv2.morphologyEx(cv2.bitwise_and(bright, redness), cv2.MORPH_OPEN, _KERNEL3)
    contours, _ = cv2.findContours(bright, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        return None
    contour = max(contours, key=cv2.contourArea)
    filled = np.zeros_like(bright)
    cv2.drawContours(filled, [contour], -1, 1, thickness=cv2.FILLED)
    return filled, contour.reshape(-1, 2), (x0, y0)


def upper_quartile(value: np.ndarray, mask: np.ndarray) -> int | None:
    """The 75th percentile of a uint8 image's values under a mask (None when it is empty)."""
    counts = np.cumsum(cv2.calcHist([value], [0], mask, [256], [0, 256]).ravel())
    if counts[-1] == 0:
        return None
    return int(np.searchsorted(counts, 0.75 * counts[-1]))


def back_project(
    homography: np.ndarray, u: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Plane coordinates (x, y) of pixels (u, v), and each pixel's footprint on the plane
    (m²; for x' = Hx / (h3·x) the Jacobian determinant is det(H) / (h3·x)^3). A pixel whose
    ray meets the plane behind the camera gets footprint 0."""
    (a, b, c), (d, e, f), (g, h, i) = homography
    inv_depth = g * u + h * v + i
    ahead = inv_depth > 0
    depth = 1.0 / np.where(ahead, inv_depth, 1.0)
    x, y = (a * u + b * v + c) * depth, (d * u + e * v + f) * depth
    footprint = np.where(ahead, abs(np.linalg.det(homography)) * depth**3, 0.0)
    return x, y, footprint


def measure_face(
    filled: np.ndarray, contour: np.ndarray, offset: tuple[int, int], homography: np.ndarray
) -> PlaneFace | None:
    """Area, centroid and yaw of a top face on the plane of `homography`; None when the
    face is not a plausible square (partly hidden, merged, or not in front of the camera)."""
    moments = plane_moments(filled, offset, homography)
    if moments is None:
        return None
    area, centroid = moments
    x0, y0 = offset
    ox, oy, _ = back_project(homography, contour[:, 0] + float(x0), contour[:, 1] + float(y0))
    outline = np.column_stack((ox, oy))
    rect = cv2.minAreaRect((outline * 1000.0).astype(np.float32))
    a, b = rect[1]
    if min(a, b) <= 0 or max(a, b) / min(a, b) > MAX_ASPECT or area * 1e6 < MIN_FILL * a * b:
        return None
    corners = cv2.boxPoints(rect)
    # The box's first edge gives the first guess; minAreaRect's angle convention changed
    # across OpenCV versions, its corners' did not.
    first = corners[1] - corners[0]
    guess = math.atan2(float(first[1]), float(first[0]))
    yaw = refine_yaw(outline, centroid, guess, math.sqrt(area) / 2)
    return PlaneFace(area, centroid, normalise_yaw(yaw))


def plane_moments(
    filled: np.ndarray, offset: tuple[int, int], homography: np.ndarray
) -> tuple[float, np.ndarray] | None:
    """Area (m²) and centroid (x, y) on the plane of the pixels set in `filled`.

    Each pixel counts with its footprint det(H)/w³ at the plane point n/w (n = H·p, w its
    third row, linear in the pixel p). Both are expanded to second order about the image
    centroid, so the sums need only the image moments up to order 2: exact for a camera
    looking straight down (w constant), and within (size/distance)³ otherwise.
    """
    m = cv2.moments(filled, binaryImage=True)
    if m["m00"] == 0:
        return None
    p0 = np.array([m["m10"] / m["m00"] + offset[0], m["m01"] / m["m00"] + offset[1], 1.0])
    n0 = homography @ p0
    w0 = float(n0[2])
    if w0 <= 0.0:
        return None
    spread = np.array([[m["mu20"], m["mu11"]], [m["mu11"], m["mu02"]]])
    grad_w = homography[2, :2]
    e2 = float(grad_w @ spread @ grad_w) / w0**2  # sum of ((grad_w . dp) / w0)^2
    det = abs(float(np.linalg.det(homography)))
    area = det / w0**3 * (m["m00"] + 6.0 * e2)
    cross = homography[:2, :2] @ spread @ grad_w / w0  # sum of (grad_n . dp)(grad_w . dp) / w0
    weighted = det / w0**4 * (n0[:2] * (m["m00"] + 10.0 * e2) - 4.0 * cross)
    return area, weighted / area


def refine_yaw(outline: np.ndarray, centre: np.ndarray, yaw: float, half: float) -> float:
    """The yaw of a square's edges from its outline points (plane coordinates, metres) and
    a first guess `yaw` within a few degrees.

    Points are assigned to the four edges in the frame of the guess; the middle of each
    edge is fitted with one common small rotation (least squares over the four edges, each
    with its own offset). A second pass changed no measured result.
    """
    d = outline - centre
    c, s = math.cos(yaw), math.sin(yaw)
    a, b = d @ np.array([c, s]), d @ np.array([-s, c])
    on_a = np.abs(a) >= np.abs(b)
    # On an edge of constant a, a = const - delta*b; on one of constant b, b = const + delta*a.
    along, across = np.where(on_a, b, a), np.where(on_a, a, b)
    edge = np.where(on_a, (a < 0).astype(int), 2 + (b < 0))
    keep = np.abs(along) < EDGE_CENTRE_SHARE * half
    edge, t, q = edge[keep], along[keep], across[keep]
    n, st, sq, stq, stt = (np.bincount(edge, weights=w, minlength=4)
                           for w in (None, t, q, t * q, t * t))
    used = n >= 3
    if not used.any():
        return yaw
    n, st, sq, stq, stt = n[used], st[used], sq[used], stq[used], stt[used]
    cov, var = stq - st * sq / n, stt - st * st / n
    if var.sum() <= 0.0:
        return yaw
    sign = np.array([-1.0, -1.0, 1.0, 1.0])[used]
    return yaw + float((sign * cov).sum() / var.sum())


def solve_size(face: PlaneFace, plane_z: float, camera_centre: np.ndarray, belt_height: float
               ) -> tuple[float, np.ndarray]:
    """Edge length s (m) and the top face's centre (x, y) on the plane z = belt + s.

    Ray intersections with horizontal planes scale about the camera's nadir: a length L
    measured on the plane z_m is L·(C_z - z)/(C_z - z_m) on the plane z. Asking the top
    face's side at z = belt + s to equal s gives s = L·(C_z - belt) / (C_z - z_m + L).
    """
    side = math.sqrt(face.area)
    height = float(camera_centre[2])
    s = side * (height - belt_height) / (height - plane_z + side)
    scale = (height - belt_height - s) / (height - plane_z)
    nadir = camera_centre[:2]
    return s, nadir + scale * (face.centroid - nadir)
