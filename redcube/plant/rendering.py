"""PyBullet's CPU renderer as the cell uses it: one call, and the geometry of its images.

`render` draws a whole frame; `Projection` holds the two matrices PyBullet passes to
TinyRenderer (single-precision values, used here in double precision) and answers, for the
composited camera (redcube/plant/compositing.py): where a pixel's ray goes, where a box
lands in the image, and the projection matrix of a window of the image whose pixels sample
exactly the points the whole image's pixels sample.

TinyRenderer samples pixel (x, y) of its buffer at the integer window coordinate (x, y),
with y up, then flips the rows; so image pixel (u, v) is window point (u, H - 1 - v), and
NDC = 2 · window / size - 1 on each axis. A triangle covers a pixel when that point is inside
it (barycentric coordinates computed in double from single-precision corners).
"""

from __future__ import annotations

import numpy as np
import pybullet as p

LIGHT_DIRECTION = (0.3, 0.5, 1.0)
"""Fixed light so that renders do not depend on the renderer's defaults."""

_CORNER_PICK = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=bool)

Rect = tuple[int, int, int, int]
"""A window of an image: (u0, v0, u1, v1), columns u0..u1-1 and rows v0..v1-1."""


def render_rgbd(
    client: int, width: int, height: int, view: list[float], proj: list[float]
) -> tuple[np.ndarray, np.ndarray]:
    """RGB (H, W, 3) uint8 (a view into the renderer's RGBA) and depth (H, W) float32 in
    [0, 1] (1 where nothing was drawn), with the CPU renderer, no shadows, no mask."""
    _, _, rgba, depth, _ = p.getCameraImage(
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
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
    return rgb, np.asarray(depth, dtype=np.float32).reshape(height, width)


def render(
    client: int, width: int, height: int, view: list[float], proj: list[float]
) -> np.ndarray:
    """A whole RGB frame, (H, W, 3) uint8, C-contiguous."""
    return copy_pixels(render_rgbd(client, width, height, view, proj)[0])


_PIXEL = np.dtype((np.void, 3))
"""One RGB pixel as a single 3-byte item. numpy moves arrays whose last axis has 3 bytes
one byte at a time, through strided loops: a masked copy of a 640 x 480 window took 6 ms
that way, 0.2-0.3 ms as 3-byte items, and a copy of the renderer's RGB out of its RGBA
2-4 ms against 1."""


def copy_pixels(rgb: np.ndarray) -> np.ndarray:
    """A C-contiguous copy of an RGB image (H, W, 3) uint8 whose pixels' bytes are
    contiguous (a view into an RGBA buffer, say)."""
    out = np.empty(rgb.shape, dtype=np.uint8)
    out.view(_PIXEL)[..., 0] = rgb.view(_PIXEL)[..., 0]
    return out


def paste_pixels(dst: np.ndarray, src: np.ndarray, where: np.ndarray) -> None:
    """`dst[where] = src[where]` for RGB images (H, W, 3) uint8 and a mask (H, W): what
    `np.copyto(dst, src, where=where[:, :, None])` does, pixel by pixel."""
    np.copyto(dst.view(_PIXEL)[..., 0], src.view(_PIXEL)[..., 0], where=where)


class Projection:
    """The renderer's camera: view and projection matrices (column-major, as PyBullet takes
    them) for an image of `width` × `height`."""

    def __init__(self, width: int, height: int, view: list[float], proj: list[float]) -> None:
        self.width, self.height = int(width), int(height)
        self.view, self.proj = list(view), list(proj)
        self.V = np.array(self.view, dtype=float).reshape(4, 4).T
        self.P = np.array(self.proj, dtype=float).reshape(4, 4).T
        self._inv_pv = np.linalg.inv(self.P @ self.V)
        # as TinyRenderer derives them from the projection matrix
        self.near = self.proj[14] / (self.proj[10] - 1.0)
        self.far = self.proj[14] / (self.proj[10] + 1.0)
        self.eye = np.linalg.inv(self.V)[:3, 3]
        """The camera's position in frame 0."""

    def to_eye(self, points: np.ndarray) -> np.ndarray:
        """World points (..., 3) in the camera's eye frame (OpenGL: looking along -z)."""
        return points @ self.V[:3, :3].T + self.V[:3, 3]

    def eye_to_pixels(self, eye: np.ndarray) -> np.ndarray:
        """Eye-frame points (..., 3) in front of the camera as image coordinates (..., 2)
        (u right, v down, pixel centres at integers)."""
        clip = eye @ self.P[:3, :3].T + self.P[:3, 3]
        w = eye @ self.P[3, :3] + self.P[3, 3]
        u = (clip[..., 0] / w + 1.0) * (self.width / 2)
        y = (clip[..., 1] / w + 1.0) * (self.height / 2)
        return np.stack([u, self.height - 1 - y], axis=-1)

    def rays(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World points on the near plane and unit directions of the rays through image
        points (u, v) (arrays of one shape)."""
        x = 2.0 * np.asarray(u, dtype=float) / self.width - 1.0
        y = 2.0 * (self.height - 1 - np.asarray(v, dtype=float)) / self.height - 1.0
        ends = []
        for z in (-1.0, 1.0):
            ndc = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=-1)
            world = ndc @ self._inv_pv.T
            ends.append(world[..., :3] / world[..., 3:])
        direction = ends[1] - ends[0]
        return ends[0], direction / np.linalg.norm(direction, axis=-1, keepdims=True)

    def window(self, rect: Rect) -> list[float]:
        """The projection matrix that renders `rect` of the image at its own size, each
        pixel sampling the point the whole image's pixel samples (an off-axis frustum)."""
        u0, v0, u1, v1 = rect
        w, h = u1 - u0, v1 - v0
        y0 = self.height - v1  # the window's first row in the renderer's (upward) rows
        q = self.P.copy()
        q[0] = (self.width / w) * self.P[0] + ((self.width - 2 * u0 - w) / w) * self.P[3]
        q[1] = (self.height / h) * self.P[1] + ((self.height - 2 * y0 - h) / h) * self.P[3]
        return q.T.reshape(-1).tolist()

    def box_rects(self, eye_lo: np.ndarray, eye_hi: np.ndarray, margin: int) -> list[Rect]:
        """For each eye-frame box [eye_lo[i], eye_hi[i]] (arrays (N, 3)), the window, grown by
        `margin` pixels and clipped to the image, that holds the image of the box where it
        is beyond the near plane (the renderer clips triangles there); boxes wholly nearer
        than the near plane, behind the camera or out of view give none."""
        near = self.near
        ahead = -eye_lo[:, 2] >= near  # eye z is negative in front of the camera
        lo, hi = eye_lo[ahead], eye_hi[ahead]
        if not len(lo):
            return []
        hi = hi.copy()
        hi[:, 2] = np.minimum(hi[:, 2], -near)
        corners = np.where(_CORNER_PICK, hi[:, None, :], lo[:, None, :])  # (N, 8, 3)
        uv = self.eye_to_pixels(corners)
        u0 = np.maximum(np.floor(uv[..., 0].min(axis=1)) - margin, 0).astype(int)
        v0 = np.maximum(np.floor(uv[..., 1].min(axis=1)) - margin, 0).astype(int)
        u1 = np.minimum(np.ceil(uv[..., 0].max(axis=1)) + margin + 1, self.width).astype(int)
        v1 = np.minimum(np.ceil(uv[..., 1].max(axis=1)) + margin + 1, self.height).astype(int)
        keep = (u0 < u1) & (v0 < v1)
        return list(
            zip(
                u0[keep].tolist(),
                v0[keep].tolist(),
                u1[keep].tolist(),
                v1[keep].tolist(),
                strict=True,
            )
        )
