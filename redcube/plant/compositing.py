"""The composited camera: TinyRenderer's own pixels, without drawing the belt every frame.

Filling the belt's pixels is almost all of what a full frame costs, and what the camera
sees of the belt is a ring of flat-topped slats of two shades sliding along one axis under a
fixed directional light, with no shadows. TinyRenderer shades a face from its normal, its
colour and the light alone (primitive shapes have no texture; its specular term depends on
the light, not on the eye), so every pixel that sees the top of a slat has one of two
colours, and which one depends only on where the pixel's ray meets the belt's top plane and
where the slats are. So the camera:

1. at start-up renders, in a scratch physics client holding only the belt's slats and the
   container, three pictures with depth: no slats (`N`), every slat dark (`D`), every slat
   light (`L`). `D` and `L` are each drawn three times with the slats shifted by a third of
   a pitch and a pixel keeps the value two of them agree on, so that the lines where two
   slats meet and the diagonals of their top faces (where a pixel centre can fall between
   two triangles) are not baked into the pictures;
2. knows for every pixel that sees the belt's top the distance `a` along the belt where
   the pixel's ray, through the renderer's own matrices, meets the top plane;
3. per frame takes each such pixel from `N`, `D` or `L` by the slat that covers `a`, if
   any: the ring's layout is a function of the belt's travel. For the default camera every
   image row is a line of constant `a`, and this is a gather of rows;
4. renders everything else — the arm's links by their visual shapes (some have no
   collision shape), the gripper, the cubes, any other body — in windows around the image
   of their bounding boxes, with the slats and the container hidden, and keeps a window's
   pixel where its depth is nearer than or equal to the belt picture's (TinyRenderer keeps
   the later-drawn body on equal depth, and the slats and the container are created before
   the arm and the cubes).

A window is rendered with an off-axis projection (`Projection.window`) whose pixels sample
exactly the points the whole image's pixels sample; the renderer's single-precision
arithmetic then differs from the whole frame's by an ulp, so a pixel whose centre lies
within about 1e-4 px of an object's edge can come out on the other side. The belt's own
pixels decide the same way: where a slat's edge passes within `TIE_PX` of the sampling
points of more than `MAX_TIE_PIXELS` belt pixels (any belt row of the default camera), the
frame is rendered in full instead.

It holds when the camera sees only the slats' top faces: it is above the belt's top,
between the belt's ends (by half a pitch: the ends of the ring move as slats wrap) and
between its sides, and the whole belt lies between the near and far planes.
`compositing_problem` says why not otherwise, and the camera then renders every frame in
full (docs/plant.md, "The camera").
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pybullet as p

from redcube.plant.belt import SLAT_COLORS, Belt
from redcube.plant.config import BeltConfig, ContainerConfig
from redcube.plant.rendering import (
    Projection,
    Rect,
    copy_pixels,
    paste_pixels,
    render,
    render_rgbd,
)
from redcube.plant.scene import add_container, add_floor, show_floor

TIE_PX = 3e-4
"""How close (in pixels, along the belt) a slat edge may come to a belt pixel's sampling
point before the frame is rendered in full. Measured: placing an edge at a known distance
from a row, the row came out as predicted in every trial from 1e-4 px on (360 trials each
side), and not always at 5e-5 px or less."""
MAX_TIE_PIXELS = 6
"""A frame with more belt pixels than this that close to a slat edge is rendered in full.
A row of the default camera has hundreds, so any such row does it; a camera that sees the
slats' edges across its rows has a few such pixels in many frames, and takes them as
predicted (right in every trial from 1e-4 px on)."""
ROW_SPREAD_PX = 1e-2
"""A camera whose belt rows each see one distance along the belt (to this many pixels) is
composited row by row; any other pose pixel by pixel."""
WINDOW_MARGIN_PX = 2
WINDOW_COST_PX = 6000
"""Two windows are drawn as one when that adds fewer pixels than this: a window costs
about as much as filling this many pixels of a cleared buffer."""
PHASES = 3
ARM_STILL_M = 1e-4
"""The side view draws the arm again when a link has moved by more than this (m, or rad of
quaternion): a fortieth of one of its pixels."""
Visual = tuple[int, int, int, tuple[float, ...]]
"""A visual shape as (body, link, shape index or -1 for all of the link's, colour)."""
Containers = ContainerConfig | Sequence[ContainerConfig]
"""The cell's container, or its containers (one per arm), in the order they were made."""


def _boxes(container: Containers) -> list[ContainerConfig]:
    return [container] if isinstance(container, ContainerConfig) else list(container)


def compositing_problem(belt: BeltConfig, projection: Projection) -> str | None:
    """Why the belt's image would not be a function of its travel from this camera (the
    camera could see a slat's side or end face, or the belt is clipped), or None."""
    pitch = belt.length / max(2, round(belt.length / belt.slat_pitch))
    geometry = _BeltGeometry(belt, pitch)
    along, across, height = geometry.local(projection.eye)
    if height <= 0.0:
        return "the camera is not above the belt's top, so it could see the slats' sides"
    if not pitch / 2 <= along <= belt.length - pitch / 2:
        return (
            "the camera is beyond the belt's end (or within half a slat of it), so it "
            "could see the ends of slats that come and go as they wrap around"
        )
    if abs(across) >= belt.width / 2:
        return "the camera is beside the belt, so it could see the slats' side faces"
    corners = np.array(
        [
            geometry.point(a, c, 0.0)
            for a in (-2 * pitch, belt.length + 2 * pitch)
            for c in (-belt.width / 2, belt.width / 2)
        ]
    )
    depth = -projection.to_eye(corners)[:, 2]
    if depth.min() <= projection.near:
        return "part of the belt is nearer than the camera's near plane"
    if depth.max() >= projection.far:
        return "part of the belt is beyond the camera's far plane"
    return None


@dataclass(frozen=True)
class _BeltGeometry:
    cfg: BeltConfig
    pitch: float

    @property
    def yaw(self) -> float:
        return self.cfg.pose.rpy[2]

    @property
    def direction(self) -> np.ndarray:
        return np.array([math.cos(self.yaw), math.sin(self.yaw), 0.0])

    @property
    def start(self) -> np.ndarray:
        return np.array(self.cfg.pose.xyz) - self.direction * self.cfg.length / 2

    def local(self, xyz: np.ndarray) -> tuple[float, float, float]:
        """(along, across, height above the top) of a point."""
        d, rel = self.direction, np.asarray(xyz, dtype=float) - self.start
        return (
            float(rel[0] * d[0] + rel[1] * d[1]),
            float(-rel[0] * d[1] + rel[1] * d[0]),
            float(xyz[2] - self.cfg.pose.xyz[2]),
        )

    def point(self, along: float, across: float, up: float) -> np.ndarray:
        """The point `along` the belt from its start, `across` from its centre line (left
        of travel > 0), `up` above its top."""
        d = self.direction
        side = np.array([-d[1], d[0], 0.0])
        return self.start + d * along + side * across + np.array([0.0, 0.0, up])


class BeltPicture:
    """The camera's picture of the belt and the static scene as a function of the slats'
    layout: `compose(offsets)` gives the frame's pixels, or None when a slat edge is too
    close to a belt pixel's sampling point to tell which slat the renderer would draw."""

    def __init__(self, projection: Projection, belt: BeltConfig, container: Containers):
        self.m = projection
        self.count = max(2, round(belt.length / belt.slat_pitch))
        self.pitch = belt.length / self.count
        self.geometry = _BeltGeometry(belt, self.pitch)
        stack_rgb, stack_depth = _pictures(projection, belt, container, self.count)
        h, w = projection.height, projection.width
        self.rgb = stack_rgb  # (3, H, W, 3): N, D, L
        self.depth = stack_depth  # (3, H, W)
        belt_px = np.any(stack_rgb[1:] != stack_rgb[0], axis=(0, 3)) | np.any(
            stack_depth[1:] != stack_depth[0], axis=0
        )
        self.belt_pixels = int(belt_px.sum())
        vs, us = np.nonzero(belt_px)
        a = self._along(us, vs)
        scale = np.maximum(np.abs(self._along(us + 1, vs) - a), np.abs(self._along(us, vs + 1) - a))
        tol = TIE_PX * scale  # metres along the belt
        self.rows = np.arange(h)
        self._flat_index = vs * w + us
        counts = np.bincount(vs, minlength=h)
        seen = np.nonzero(counts)[0]
        a_min, a_max, row_tol, row_scale = (
            np.full(h, np.inf),
            np.full(h, -np.inf),
            np.zeros(h),
            np.zeros(h),
        )
        np.minimum.at(a_min, vs, a)
        np.maximum.at(a_max, vs, a)
        np.maximum.at(row_tol, vs, tol)
        np.maximum.at(row_scale, vs, scale)
        spread_px = (a_max[seen] - a_min[seen]) / row_scale[seen]
        self.by_rows = bool(len(seen) == 0 or spread_px.max() < ROW_SPREAD_PX)
        if self.by_rows:  # one interval of distances along the belt per row
            self._rows = seen
            self._lo = a_min[seen] - row_tol[seen]
            self._hi = a_max[seen] + row_tol[seen]
            self._mid = (a_min[seen] + a_max[seen]) / 2
            self._weight = counts[seen]
        else:  # one per pixel
            self._lo, self._hi, self._mid = a - tol, a + tol, a
            self._weight = np.ones(len(a), dtype=np.int64)
        self._flat_rgb = stack_rgb.reshape(3, h * w, 3)
        self._flat_depth = stack_depth.reshape(3, h * w)

    def _along(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Distance along the belt where the rays of pixels (u, v) meet its top plane."""
        origin, direction = self.m.rays(u, v)
        top = self.geometry.cfg.pose.xyz[2]
        t = (top - origin[..., 2]) / direction[..., 2]
        hit = origin + direction * t[..., None]
        d, start = self.geometry.direction, self.geometry.start
        return (hit[..., 0] - start[0]) * d[0] + (hit[..., 1] - start[1]) * d[1]

    def compose(self, offsets: np.ndarray) -> BeltFrame | None:
        """The frame for a layout of the ring (slat i's centre at offsets[i] along the belt,
        shade i % 2), or None on a tie."""
        order = np.argsort(offsets)
        centres = offsets[order]
        if len(centres) > 1 and np.abs(np.diff(centres) - self.pitch).max() > 1e-9:
            return None  # not a contiguous ring: nothing this picture can stand for
        shade = order % 2
        first = centres[0] - self.pitch / 2  # boundaries at first + j * pitch, j = 0..count
        j_lo = np.maximum(np.ceil((self._lo - first) / self.pitch), 0)
        j_hi = np.minimum(np.floor((self._hi - first) / self.pitch), self.count)
        ties = int(self._weight[j_lo <= j_hi].sum())
        if ties > MAX_TIE_PIXELS:
            return None
        k = np.floor((self._mid - first) / self.pitch).astype(np.int64)
        inside = (k >= 0) & (k < self.count)
        which = np.where(inside, 1 + shade[np.clip(k, 0, self.count - 1)], 0)
        if self.by_rows:
            sel = np.zeros(self.m.height, dtype=np.int64)
            sel[self._rows] = which
            return BeltFrame(self, sel, None, ties)
        return BeltFrame(self, None, which, ties)


class BeltFrame:
    """One frame's belt picture: its pixels, and its depth where a window needs it."""

    def __init__(
        self, picture: BeltPicture, rows: np.ndarray | None, pixels: np.ndarray | None, ties: int
    ) -> None:
        self.picture = picture
        self.ties = ties
        self._row_sel = rows
        self._pixel_sel = pixels
        self._depth: np.ndarray | None = None
        pic = picture
        if rows is not None:
            self.rgb = pic.rgb[rows, pic.rows]
        else:
            h, w = pic.m.height, pic.m.width
            flat = pic.rgb[0].reshape(h * w, 3).copy()
            flat[pic._flat_index] = pic._flat_rgb[pixels, pic._flat_index]
            self.rgb = flat.reshape(h, w, 3)

    def depth(self, rect: Rect) -> np.ndarray:
        """The belt picture's depth in a window of the image."""
        u0, v0, u1, v1 = rect
        pic = self.picture
        if self._row_sel is not None:
            return pic.depth[self._row_sel[v0:v1], pic.rows[v0:v1], u0:u1]
        if self._depth is None:
            h, w = pic.m.height, pic.m.width
            flat = pic.depth[0].reshape(h * w).copy()
            flat[pic._flat_index] = pic._flat_depth[self._pixel_sel, pic._flat_index]
            self._depth = flat.reshape(h, w)
        return self._depth[v0:v1, u0:u1]


def _pictures(
    m: Projection,
    belt: BeltConfig,
    container: Containers,
    count: int,
    floor: bool = False,
    exact: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """N, D and L (see the module's docstring), rendered in a scratch physics client.

    `exact`: the slats run two pitches past both ends of the belt and D and L are the
    majority of three phases; otherwise (the side view) one ring exactly the belt's length.
    `floor`: the floor is drawn (the side view; the camera never sees it)."""
    client = p.connect(p.DIRECT)
    try:
        if floor:
            show_floor(client, add_floor(client), True)
        for box in _boxes(container):
            add_container(client, box)
        none_rgb, none_depth = render_rgbd(client, m.width, m.height, m.view, m.proj)
        pitch = belt.length / count
        geometry = _BeltGeometry(belt, pitch)
        half = (pitch / 2, belt.width / 2, belt.slat_thickness / 2)
        quat = p.getQuaternionFromEuler((0.0, 0.0, geometry.yaw))
        slats = []
        for _ in range(count + 4 if exact else count):
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
            slats.append(p.createMultiBody(0.0, -1, vis, (0, 0, 0), quat, physicsClientId=client))
        shaded = [(none_rgb.copy(), none_depth.copy())]
        for color in SLAT_COLORS:
            for body in slats:
                p.changeVisualShape(body, -1, rgbaColor=color, physicsClientId=client)
            drawn = []
            for phase in range(PHASES if exact else 1):
                for k, body in enumerate(slats):
                    along = (k + 0.5 - 2 * exact) * pitch + pitch * phase / PHASES
                    centre = geometry.point(along, 0.0, -belt.slat_thickness / 2)
                    p.resetBasePositionAndOrientation(
                        body, centre.tolist(), quat, physicsClientId=client
                    )
                rgb, depth = render_rgbd(client, m.width, m.height, m.view, m.proj)
                drawn.append((copy_pixels(rgb), depth.copy()))
            shaded.append(_majority(drawn) if exact else drawn[0])
    finally:
        p.disconnect(client)
    return np.stack([s[0] for s in shaded]), np.stack([s[1] for s in shaded])


def _majority(drawn: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Per pixel, the colour and depth that at least two of three pictures agree on (the
    first picture's where none agree: no such pixel has been seen)."""
    (r0, d0), (r1, d1), (r2, d2) = drawn

    def same(ra, da, rb, db):
        return np.all(ra == rb, axis=2) & (da == db)

    take_second = ~same(r0, d0, r1, d1) & ~same(r0, d0, r2, d2) & same(r1, d1, r2, d2)
    rgb, depth = r0.copy(), d0.copy()
    rgb[take_second], depth[take_second] = r1[take_second], d1[take_second]
    return rgb, depth


Meshed = dict[tuple[int, int], tuple[list[Rect], tuple[Visual, ...]]]
"""For each (body, link) drawn with a mesh: its windows, and its shapes as (body, link,
shape index, colour) to show it again once hidden."""
Posed = tuple["_Shapes", np.ndarray | None, np.ndarray | None]
"""A body's visible shapes, and their link frames' rotations and positions now."""
Layer = list[tuple[Rect, np.ndarray, np.ndarray]]
"""Windows rendered: each window with its RGB and depth."""


class Windows(list[Rect]):
    """The windows `Foreground.windows` chose, and where each meshed link's pixels could be
    when it chose them: `Foreground.draw` hides the links that reach no pixel of a window
    while it draws that window (given a plain list of windows, it hides none)."""

    def __init__(self, rects: list[Rect], meshed: Meshed) -> None:
        super().__init__(rects)
        self.meshed = meshed


class Foreground:
    """Every body but the belt's slats, the container and the floor: where it is in the
    image (windows around its visual shapes' boxes) and what it looks like there."""

    def __init__(
        self,
        client: int,
        projection: Projection,
        background: list[int],
        hidden: Callable[[], list[Visual]],
    ) -> None:
        self.client = client
        self.m = projection
        self.background = frozenset(background)
        self.hidden = hidden
        """The background's visible shapes now: hidden while windows are drawn."""
        self._shapes: dict[int, tuple[tuple, _Shapes]] = {}

    def bodies(self) -> list[int]:
        """The foreground bodies now (any body the cell or a caller has added)."""
        c = self.client
        ids = [
            p.getBodyUniqueId(i, physicsClientId=c)
            for i in range(p.getNumBodies(physicsClientId=c))
        ]
        return [b for b in ids if b not in self.background]

    def windows(
        self, bodies: list[int] | None = None, posed: dict[int, Posed] | None = None
    ) -> Windows:
        """Windows of the image that hold every foreground pixel (of `bodies`, by default
        all), few and small, with where each meshed link's pixels can be now. `posed` has
        the bodies' shapes where they are now, if the caller has them (`Foreground.posed`)."""
        meshed: Meshed = {}
        rects: list[Rect] = []
        for body in self.bodies() if bodies is None else bodies:
            rects += self.body_windows(body, meshed, None if posed is None else posed[body])
        return Windows(merge_windows(rects), meshed)

    def posed(self, body: int) -> Posed:
        """A body's visible shapes and where their link frames are now (rotations (S, 3, 3)
        and positions (S, 3), none for a body whose shapes' extent is unknown)."""
        shapes = self._shapes_of(body)
        if shapes.whole or not len(shapes.link_of):
            return shapes, None, None
        rot, pos = _link_frames(self.client, body, shapes)
        return shapes, rot, pos

    def body_windows(
        self, body: int, meshed: Meshed | None = None, posed: Posed | None = None
    ) -> list[Rect]:
        """One window per visual shape of a body that is in view; each link drawn with a
        mesh's own windows go into `meshed` too."""
        m = self.m
        shapes, rot, pos = self.posed(body) if posed is None else posed
        if shapes.whole:
            return [(0, 0, m.width, m.height)]
        if rot is None or pos is None:
            return []
        world = np.einsum("sij,skj->ski", rot, shapes.corners) + pos[:, None, :]
        eye = m.to_eye(world)
        lo, hi = eye.min(axis=1), eye.max(axis=1)
        if not shapes.meshed:
            return m.box_rects(lo, hi, WINDOW_MARGIN_PX)
        rects: list[Rect] = []
        for link, restore in shapes.meshed:
            of_link = shapes.links.index(link) == shapes.link_of
            link_rects = m.box_rects(lo[of_link], hi[of_link], WINDOW_MARGIN_PX)
            if meshed is not None:
                meshed[(body, link)] = (link_rects, restore)
            rects += link_rects
        rest = ~np.isin(shapes.link_of, [shapes.links.index(link) for link, _ in shapes.meshed])
        return rects + m.box_rects(lo[rest], hi[rest], WINDOW_MARGIN_PX)

    def _shapes_of(self, body: int) -> _Shapes:
        data = tuple(p.getVisualShapeData(body, physicsClientId=self.client))
        cached = self._shapes.get(body)
        if cached is None or cached[0] != data:  # new, changed, or a reused body id
            cached = (data, _Shapes.of(self.client, body, data))
            self._shapes[body] = cached
        return cached[1]

    def draw(
        self, windows: list[Rect], also_hidden: Sequence[Visual] = ()
    ) -> list[tuple[Rect, np.ndarray, np.ndarray]]:
        """Each window rendered with the background (and `also_hidden`) hidden: (window,
        rgb, depth)."""
        c, m = self.client, self.m
        out: list[tuple[Rect, np.ndarray, np.ndarray]] = []
        if not windows:
            return out
        shown = [*self.hidden(), *also_hidden]
        meshed = windows.meshed if isinstance(windows, Windows) else {}
        _hide(c, shown)
        try:
            for rect in windows:
                # A meshed link none of whose shapes can reach the window is hidden while the
                # window is drawn: the renderer transforms every triangle of every shape it
                # draws, wherever it lands (~100 000 for the Panda's links), and one that
                # reaches no pixel of the window changes none.
                away = [
                    visual
                    for link_rects, restore in meshed.values()
                    if not any(_overlap(rect, r) for r in link_rects) and _one_colour(restore)
                    for visual in restore
                ]
                _hide(c, away)
                try:
                    u0, v0, u1, v1 = rect
                    rgb, depth = render_rgbd(c, u1 - u0, v1 - v0, m.view, m.window(rect))
                finally:
                    _show(c, away)
                out.append((rect, rgb, depth))
        finally:
            _show(c, shown)
        return out


def _same_pose(a: Posed, b: Posed) -> bool:
    """The same shapes with their link frames where they were, bit for bit (a body whose
    shapes' extent is unknown is never taken to be still: its pose is not looked at)."""
    if a[0] is not b[0] or a[0].whole:
        return False
    if a[1] is None or b[1] is None or a[2] is None or b[2] is None:
        return a[1] is None and b[1] is None
    return bool(np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2]))


def _one_colour(visuals: Sequence[Visual]) -> bool:
    """Whether a link's shapes share one colour, so that it can be hidden (`_hide`) and
    shown again shape by shape (`_show`) without a doubt. PyBullet renders a colour given
    to one shape of a link (`shapeIndex`) on that shape alone, but can read it back as
    every shape's colour, and what it reads back is what a link is shown again in: the
    reference arm's shoulder links, of two colours, came out in one after their shapes had
    been hidden one by one (a frame 39 pixels off the full render's)."""
    return all(v[3] == visuals[0][3] for v in visuals)


def _visuals(client: int, bodies: Sequence[int]) -> list[Visual]:
    """Every visual shape of the bodies as (body, link, shape index, colour): what `_hide`
    hides and `_show` shows again."""
    out: list[Visual] = []
    for body in bodies:
        count: dict[int, int] = {}
        for shape in p.getVisualShapeData(body, physicsClientId=client):
            k = count[shape[1]] = count.get(shape[1], -1) + 1
            out.append((body, shape[1], k, tuple(shape[7])))
    return out


def _hide(client: int, visuals: Sequence[Visual]) -> None:
    for body, link in {(body, link) for body, link, _, _ in visuals}:
        p.changeVisualShape(body, link, rgbaColor=(1.0, 1.0, 1.0, 0.0), physicsClientId=client)


def _show(client: int, visuals: Sequence[Visual]) -> None:
    for body, link, shape, rgba in visuals:
        p.changeVisualShape(body, link, shapeIndex=shape, rgbaColor=rgba, physicsClientId=client)


def _overlap(a: Rect, b: Rect) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


@dataclass(frozen=True)
class _Shapes:
    """A body's visible visual shapes as boxes: for shape s, its 8 corners in its link's
    frame (`corners[s]`) and its link (`links[link_of[s]]`); `whole` when a shape's extent
    is unknown here (a plane, a mesh in a format other than OBJ and STL), and any window
    could hold it."""

    whole: bool
    links: tuple[int, ...]
    link_of: np.ndarray
    corners: np.ndarray
    base_offset: tuple[tuple[float, ...], tuple[float, ...]] | None
    """The base's URDF frame in its inertial frame (what PyBullet reports the base pose of)."""
    meshed: tuple[tuple[int, tuple[Visual, ...]], ...] = ()
    """The links with a mesh among their visible shapes, each with all its shapes as
    (body, link, shape index, colour)."""
    hideable: bool = True
    """Whether every link's shapes share one colour (`_one_colour`): the body can be hidden
    and shown again."""

    @staticmethod
    def of(client: int, body: int, data: tuple) -> _Shapes:
        links: list[int] = []
        link_of, corners = [], []
        in_link: dict[int, list[Visual]] = {}
        meshed: list[int] = []
        for shape in data:
            in_link.setdefault(shape[1], []).append(
                (body, shape[1], len(in_link.get(shape[1], [])), tuple(shape[7]))
            )
            if shape[2] == p.GEOM_MESH and shape[7][3] != 0.0 and shape[1] not in meshed:
                meshed.append(shape[1])
        unit = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        for shape in data:
            link, kind, dims, pos, orn, rgba = (
                shape[1],
                shape[2],
                shape[3],
                shape[5],
                shape[6],
                shape[7],
            )
            if rgba[3] == 0.0:
                continue  # the renderer skips invisible shapes
            box = _extent(kind, dims, shape[4])
            if box is None:
                return _Shapes(True, (), np.zeros(0, int), np.zeros((0, 8, 3)), None, (), False)
            centre, half = box
            rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
            if link not in links:
                links.append(link)
            link_of.append(links.index(link))
            corners.append((unit * half + centre) @ rot.T + np.array(pos))
        base_offset = None
        if -1 in links:
            local_pos, local_orn = p.getDynamicsInfo(body, -1, physicsClientId=client)[3:5]
            base_offset = p.invertTransform(local_pos, local_orn)
        return _Shapes(
            False,
            tuple(links),
            np.array(link_of, dtype=int),
            np.array(corners).reshape(-1, 8, 3),
            base_offset,
            tuple((link, tuple(in_link[link])) for link in meshed),
            all(_one_colour(shapes) for shapes in in_link.values()),
        )


def _extent(
    kind: int, dims: tuple[float, ...], mesh_file: bytes | str
) -> tuple[np.ndarray, np.ndarray] | None:
    """Centre and half extents of a box around a visual shape in its own frame (a little
    more), or None for shapes whose extent is not known here: a primitive's from its
    dimensions, a mesh's from its file's vertices (OBJ or STL) times its scale."""
    if kind != p.GEOM_MESH:
        half = _half_extents(kind, dims)
        return None if half is None else (np.zeros(3), half)
    name = mesh_file.decode(errors="replace") if isinstance(mesh_file, bytes) else mesh_file
    bounds = mesh_bounds(name)
    if bounds is None:
        return None
    scale = np.array(dims[:3], dtype=float)
    ends = np.stack([bounds[0] * scale, bounds[1] * scale])
    lo, hi = ends.min(axis=0), ends.max(axis=0)
    return (lo + hi) / 2, (hi - lo) / 2 * 1.01 + 1e-4


@lru_cache(maxsize=256)
def mesh_bounds(path: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The smallest and largest vertex coordinates of a mesh file (the renderer draws a
    mesh's own triangles, so they bound every pixel it covers): Wavefront OBJ (its `v`
    lines) or STL (binary or ASCII); None for another format or a file that cannot be
    read."""
    try:
        data = Path(path).read_bytes()
    except OSError:
        return None
    suffix = Path(path).suffix.lower()
    vertices: np.ndarray | None = None
    if suffix == ".obj":
        rows = [line.split()[1:4] for line in data.splitlines() if line.startswith(b"v ")]
        vertices = _floats(rows)
    elif suffix == ".stl":
        vertices = _stl_vertices(data)
    if vertices is None or not len(vertices) or not np.isfinite(vertices).all():
        return None
    return vertices.min(axis=0), vertices.max(axis=0)


def _floats(rows: list[list[bytes]]) -> np.ndarray | None:
    try:
        return np.array([[float(x) for x in row] for row in rows if len(row) == 3])
    except ValueError:
        return None


def _stl_vertices(data: bytes) -> np.ndarray | None:
    """An STL file's vertices: binary (80-byte header, a count, 50 bytes a triangle) when
    its size says so, else ASCII (`vertex x y z` lines)."""
    if len(data) >= 84:
        count = int.from_bytes(data[80:84], "little")
        if len(data) == 84 + 50 * count:
            records = np.frombuffer(data, dtype=np.uint8, offset=84).reshape(count, 50)
            return records[:, 12:48].copy().view("<f4").reshape(-1, 3).astype(float)
    rows = [line.split()[1:4] for line in data.splitlines() if line.strip().startswith(b"vertex")]
    return _floats(rows)


def _half_extents(kind: int, dims: tuple[float, ...]) -> np.ndarray | None:
    """Half extents of a box around a primitive shape in its own frame (a little more, for
    the renderer's tessellation), or None for shapes whose extent is not known here."""
    if kind == p.GEOM_BOX:
        half = np.array(dims[:3]) / 2
    elif kind == p.GEOM_SPHERE:
        half = np.full(3, dims[0])
    elif kind == p.GEOM_CYLINDER:
        half = np.array([dims[1], dims[1], dims[0] / 2])
    elif kind == p.GEOM_CAPSULE:
        half = np.array([dims[1], dims[1], dims[0] / 2 + dims[1]])
    else:  # meshes (dims are a scale), planes, height fields
        return None
    return half * 1.01 + 1e-4


def _link_frames(client: int, body: int, shapes: _Shapes) -> tuple[np.ndarray, np.ndarray]:
    """World rotation (S, 3, 3) and position (S, 3) of each shape's link frame (the URDF
    link frame, which visual shapes are placed in)."""
    quats, positions = [], []
    wanted = [j for j in shapes.links if j >= 0]
    states = (
        p.getLinkStates(body, wanted, computeForwardKinematics=1, physicsClientId=client)
        if wanted
        else ()
    )
    state_of = dict(zip(wanted, states, strict=True))
    for link in shapes.links:
        if link < 0:
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
            assert shapes.base_offset is not None
            pos, orn = p.multiplyTransforms(pos, orn, *shapes.base_offset)
        else:
            pos, orn = state_of[link][4], state_of[link][5]
        positions.append(pos)
        quats.append(orn)
    rot = np.array([p.getMatrixFromQuaternion(q) for q in quats]).reshape(-1, 3, 3)
    return rot[shapes.link_of], np.array(positions)[shapes.link_of]


def merge_windows(rects: list[Rect]) -> list[Rect]:
    """Join windows while drawing two as one costs fewer pixels than `WINDOW_COST_PX` more
    than drawing them apart (overlapping ones always)."""
    out = list(rects)
    merged = True
    while merged and len(out) > 1:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                a, b = out[i], out[j]
                union = (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))
                if _area(union) <= _area(a) + _area(b) + WINDOW_COST_PX:
                    out[i] = union
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return out


def _area(r: Rect) -> int:
    return (r[2] - r[0]) * (r[3] - r[1])


class Compositor:
    """The composited renderer of one camera in one cell: `frame()` gives what a full
    render would, from the belt picture and the foreground's windows."""

    def __init__(
        self,
        client: int,
        projection: Projection,
        belt: Belt,
        container: Containers,
        background: list[int],
        hidden: Callable[[], list[Visual]],
    ) -> None:
        self.client = client
        self.m = projection
        self.belt = belt
        self.picture = BeltPicture(projection, belt.cfg, container)
        self.foreground = Foreground(client, projection, background, hidden)
        self.frames = 0
        self.full_frames = 0
        self.windows_drawn = 0
        self.still_reused = 0
        """Frames that took the still bodies' pixels from an earlier frame."""
        self._last: dict[int, Posed] = {}
        self._still: tuple[dict[int, Posed], Layer] | None = None

    def frame(self) -> np.ndarray:
        """The camera's RGB frame now, (H, W, 3) uint8."""
        self.frames += 1
        belt_frame = self.picture.compose(self.belt.slat_offsets())
        if belt_frame is None:
            self.full_frames += 1
            self.belt.sync_slats()
            m = self.m
            return render(self.client, m.width, m.height, m.view, m.proj)
        image = belt_frame.rgb
        fg = self.foreground
        bodies = fg.bodies()
        posed = {body: fg.posed(body) for body in bodies}
        last, self._last = self._last, posed
        still = [b for b in bodies if b in last and _same_pose(last[b], posed[b])]
        moving = [b for b in bodies if b not in still]
        if not all(posed[b][0].hideable for b in moving):
            still, moving = [], bodies  # a body that cannot be hidden: no still layer
        layers = self._still_layer(still, moving, posed) if still else []
        windows = fg.windows(moving, posed)
        self.windows_drawn += len(windows)
        for rect, rgb, depth in (*layers, *fg.draw(windows)):
            u0, v0, u1, v1 = rect
            paste_pixels(image[v0:v1, u0:u1], rgb, depth <= belt_frame.depth(rect))
        return image

    def _still_layer(self, still: list[int], moving: list[int], posed: dict[int, Posed]) -> Layer:
        """The bodies that have not moved since the last frame, by themselves: drawn again
        only when that set or a pose in it changes. A body is still when its link frames are
        where they were, bit for bit (an arm holding its pose, a cube at rest in the
        container), so its pixels are the ones drawn then. The moving bodies' windows are
        drawn after it with the still bodies in them: there the renderer's depth test orders
        them as a whole frame would, and elsewhere only still bodies can have pixels."""
        cached = self._still
        if (
            cached is not None
            and len(cached[0]) == len(still)
            and all(b in cached[0] and _same_pose(cached[0][b], posed[b]) for b in still)
        ):
            self.still_reused += 1
            return cached[1]
        fg = self.foreground
        windows = fg.windows(still, posed)
        self.windows_drawn += len(windows)
        drawn = fg.draw(windows, _visuals(self.client, moving))
        layer = [(r, copy_pixels(rgb), depth.copy()) for r, rgb, depth in drawn]
        self._still = ({b: posed[b] for b in still}, layer)
        return layer


class SideView:
    """A picture of the whole cell for a person's eyes (the video's side view), put together
    the same way as the camera's but not exact: the floor, the container and the belt are
    drawn once, the belt's stripes are moved by the distance along the belt that each of its
    pixels shows (from the depth of that picture), and the arm and the cubes are rendered in
    windows, the arm again only when it has moved (`ARM_STILL_M`). What it leaves out: the
    ends of the ring move by up to half a slat as slats wrap around; here they stay where
    the belt's ends are."""

    def __init__(
        self,
        client: int,
        projection: Projection,
        belt: Belt,
        container: Containers,
        background: list[int],
        hidden: Callable[[], list[Visual]],
        arm: int | None = None,
    ) -> None:
        self.m = projection
        self.belt = belt
        self.arm = arm
        self._arm: tuple[np.ndarray, list[tuple[Rect, np.ndarray, np.ndarray]]] | None = None
        self.rgb, self.depth = _pictures(
            projection, belt.cfg, container, belt.count, floor=True, exact=False
        )
        mask = np.any(self.rgb[1] != self.rgb[0], axis=2) | (self.depth[1] != self.depth[0])
        self._index = np.flatnonzero(mask)
        vs, us = np.divmod(self._index, projection.width)
        self._along = np.clip(
            self._depth_along(us, vs, self.depth[1].reshape(-1)[self._index]),
            0.0,
            belt.cfg.length - 1e-9,
        )
        self.foreground = Foreground(client, projection, background, hidden)

    def _depth_along(self, u: np.ndarray, v: np.ndarray, depth: np.ndarray) -> np.ndarray:
        origin, direction = self.m.rays(u, v)
        near, far = self.m.near, self.m.far
        eye_depth = far * near / (far - (far - near) * depth.astype(float))
        forward = -self.m.V[2, :3]  # the camera looks along -z of its eye frame
        hit = self.m.eye + direction * (eye_depth / (direction @ forward))[:, None]
        d, start = self.belt.direction, self.belt.start
        return (hit[:, 0] - start[0]) * d[0] + (hit[:, 1] - start[1]) * d[1]

    def frame(self) -> np.ndarray:
        """The side view now, (H, W, 3) uint8."""
        belt = self.belt
        offsets = belt.slat_offsets()
        order = np.argsort(offsets)
        first = offsets[order[0]] - belt.pitch / 2
        k = np.floor((self._along - first) / belt.pitch).astype(np.int64) % belt.count
        which = 1 + order[k] % 2
        flat_rgb = self.rgb.reshape(3, -1, 3)
        image = self.rgb[0].copy()
        image.reshape(-1, 3)[self._index] = flat_rgb[which, self._index]
        depth = self.depth[0].copy()
        depth.reshape(-1)[self._index] = self.depth.reshape(3, -1)[which, self._index]
        fg = self.foreground
        others = fg.bodies()
        if (
            self.arm is not None
            and self.arm in others
            and all(fg._shapes_of(b).hideable for b in others if b != self.arm)
        ):
            others.remove(self.arm)
            layers = [*self._arm_layer(others), *fg.draw(fg.windows(others))]
        else:
            layers = fg.draw(fg.windows(others))
        for (u0, v0, u1, v1), rgb, fg_depth in layers:  # the arm first: then what is nearer
            region = depth[v0:v1, u0:u1]
            near = fg_depth <= region
            paste_pixels(image[v0:v1, u0:u1], rgb, near)
            np.copyto(region, fg_depth, where=near)
        return image

    def _arm_layer(self, others: list[int]) -> list[tuple[Rect, np.ndarray, np.ndarray]]:
        """The arm alone, rendered again only when it has moved by more than ARM_STILL_M
        (between picks it holds still: most of a run). The other bodies' windows are drawn
        with the arm in them, so the arm is always right where they are."""
        c, arm = self.foreground.client, self.arm
        assert arm is not None
        links = list(range(p.getNumJoints(arm, physicsClientId=c)))
        states = p.getLinkStates(arm, links, physicsClientId=c) if links else ()
        pose = np.array([v for s in states for v in (*s[4], *s[5])], dtype=float)
        if self._arm is not None and np.abs(self._arm[0] - pose).max() < ARM_STILL_M:
            return self._arm[1]
        layer = self.foreground.draw(
            self.foreground.windows([arm]), also_hidden=_visuals(c, others)
        )
        self._arm = (pose, [(rect, copy_pixels(rgb), depth.copy()) for rect, rgb, depth in layer])
        return self._arm[1]
