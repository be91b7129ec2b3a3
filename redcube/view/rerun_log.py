"""`redcube run --rerun FILE.rrd`: a recording of the run for the Rerun viewer.

Everything is on one timeline, `sim_time` (simulated seconds), so the viewer scrubs
through the run:

- `world/...`: the plant's bodies (`Plant.bodies()`: for the conveyor cell the TCP, the
  cubes, the belt, the container) as 3-D poses, every `BODIES_EVERY_MS`; a camera body gets
  its pinhole, and under it (`world/<camera>/image`) the device's images as they were
  sensed (JPEG);
- what a receptor reading a camera reported: each pose field of its output buffers named
  `T_C…` (a pose in the camera frame, by the spec's monogram names, e.g. r1_1's `T_CG_c`)
  as a 3-D box under the camera — as wide as the buffer's `w` field when it has one — and
  as the box's outline on the image, at every step that wrote the buffer; cleared at a
  step that did not;
- `behaviours/<sub>`: each subsystem's behaviour as a state lane (`<sub>` is
  `<agent>/<sub>` when the system has several agents);
- `fields/<sub>/<target>/<name>`: chosen fields as time series (`redcube trace plot`'s
  paths and defaults), an enum or a boolean as a state lane;
- `plant/progress`: the plant's progress text when it changes.

Needs the optional `rerun` extra (`pip install 'redcube[rerun]'`): rerun-sdk 0.46 or later.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from redcube.errors import Diagnostic, Location, SpecError
from redcube.plants.base import Body, Plant
from redcube.runtime.observe import Observer, RunView, camera_reports
from redcube.runtime.trace import trace_layout
from redcube.runtime.values import to_json
from redcube.spec import ir
from redcube.spec.types import REGISTRY, to_number
from redcube.view.palette import behaviour_rgb
from redcube.view.series import (
    FieldRef,
    bind_refs,
    check_refs,
    declared_fields,
    default_panels,
    parse_ref,
    source_of,
)

MISSING = (
    "--rerun needs the Rerun SDK, which is not installed: pip install 'redcube[rerun]' "
    "(or pip install 'rerun-sdk>=0.46')"
)
BODIES_EVERY_MS = 40
"""How often the plant's bodies are logged (25 times per simulated second)."""
JPEG_QUALITY = 85
TIMELINE = "sim_time"


def rerun_available() -> bool:
    try:
        import rerun  # noqa: F401
    except ImportError:
        return False
    return True


def check_request(system: ir.System, fields: Sequence[str]) -> list[FieldRef]:
    """The fields to record, checked against the spec before anything runs (SpecError,
    located at --rerun-field, with did-you-mean); none named: the default set."""
    if not rerun_available():
        raise SpecError([Diagnostic(Location("--rerun"), MISSING)])
    header = trace_layout(system)
    if fields:
        refs = [parse_ref(f) for text in fields for f in text.split(",") if f.strip()]
        refs = bind_refs(refs, header)
        try:
            check_refs(refs, header)
        except SpecError as exc:
            raise SpecError(
                [
                    Diagnostic(Location("--rerun-field"), d.message, hint=d.hint)
                    for d in exc.diagnostics
                ]
            ) from None
        return refs
    panels, _ = default_panels(header)
    return [r for p in panels for r in p.refs]


class RerunRecorder(Observer):
    """Writes the recording as the run goes (an observer: charged to no subsystem)."""

    name = "the Rerun recording"

    def __init__(
        self, path: Path, system: ir.System, plant: Plant | None, fields: Sequence[FieldRef]
    ) -> None:
        self.path = Path(path)
        self.system = system
        self.plant = plant
        header = trace_layout(system)
        self.declared = declared_fields(header)
        self.fields = [(ref, source_of(ref, header), self._kind(ref)) for ref in fields]
        self.cameras = _camera_devices(system)
        self.reports = camera_reports(system.subsystems(), self.cameras)
        self.rec: Any = None
        self.last_behaviour: dict[str, str] = {}
        self.last_state: dict[str, str] = {}
        self.progress = ""
        self.camera_entity: dict[str, str] = {}  # device -> world/<body>
        self.intrinsics: dict[str, np.ndarray] = {}
        self.shown: set[str] = set()
        self.static_done = False

    def _kind(self, ref: FieldRef) -> str:
        return str(self.declared.get(ref.sub, {}).get(ref.target, {}).get(ref.name, {}).get("kind"))

    # -- the observer --------------------------------------------------------------------
    def start(self, view: RunView) -> None:
        import rerun as rr

        self.rr = rr
        self.rec = rr.RecordingStream(f"redcube {self.system.name}", send_properties=False)
        self.rec.set_log_time_enabled(False)
        self.rec.save(str(self.path), default_blueprint=self._blueprint(self._camera_bodies()))
        self.rec.set_time(TIMELINE, duration=0.0)
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for sub in view.subsystems:
            names = list(self.system.subsystem(sub).behaviours)
            self.rec.log(
                f"behaviours/{_entity(sub)}",
                rr.StateConfiguration(values=names, colors=_colours(len(names))),
                static=True,
            )
        for ref, _, kind in self.fields:
            k = REGISTRY.get(kind)
            if k is not None and k.enumerable:
                declared = self.declared[ref.sub][ref.target][ref.name].get("values", [])
                values = list(k.levels(tuple(declared)))
                self.rec.log(
                    _field_path(ref),
                    rr.StateConfiguration(values=values, colors=_colours(len(values))),
                    static=True,
                )
        self._bodies()

    def tick(self, view: RunView) -> None:
        rr, rec = self.rr, self.rec
        rec.set_time(TIMELINE, duration=view.t_ms / 1000.0)
        for sub in view.subsystems:
            if view.stepped(sub):
                behaviour = view.behaviour(sub) or ""
                if self.last_behaviour.get(sub) != behaviour:
                    self.last_behaviour[sub] = behaviour
                    rec.log(f"behaviours/{_entity(sub)}", rr.StateChange(state=behaviour))
        for ref, source, kind in self.fields:
            self._field(view, ref, source, kind)
        for device, channel in self.cameras.items():
            sensed = view.sensed(device)
            if sensed is not None and device in self.camera_entity:
                image = np.asarray(sensed[channel])
                rec.log(
                    f"{self.camera_entity[device]}/image",
                    rr.Image(image, color_model="RGB").compress(jpeg_quality=JPEG_QUALITY),
                )
        for r in self.reports:
            if view.stepped(r.sub):
                self._report(view, r.sub, r.buffer, r.pose, r.width, r.device)
        if view.t_ms % BODIES_EVERY_MS == 0:
            self._bodies()
            text = self.plant.progress_text() if self.plant is not None else ""
            if text and text != self.progress:
                self.progress = text
                rec.log("plant/progress", rr.TextLog(text))

    def close(self) -> None:
        if self.rec is not None:
            self.rec.flush()
            self.rec.disconnect()
            self.rec = None

    # -- parts -----------------------------------------------------------------------------
    def _field(self, view: RunView, ref: FieldRef, source: tuple[str, str, str], kind: str) -> None:
        sub, target, name = source
        if not view.stepped(sub):
            return
        if target == "memory":
            if name not in view.memory(sub):
                return
            value = to_json(view.memory(sub)[name])
        else:
            written = view.written(sub, target)
            if written is None or written.t_ms != view.t_ms or name not in written.values:
                return
            value = to_json(written.values[name])
        rr, path = self.rr, _field_path(ref)
        k = REGISTRY.get(kind)
        if k is not None and k.enumerable:
            state = k.level(value)
            if self.last_state.get(path) != state:
                self.last_state[path] = state
                self.rec.log(path, rr.StateChange(state=state))
            return
        for suffix, labels, numbers in _components(kind, value, ref.component):
            entity = path + suffix
            if entity not in self.shown:
                self.shown.add(entity)
                self.rec.log(entity, rr.SeriesLines(names=labels), static=True)
            self.rec.log(entity, rr.Scalars(numbers))

    def _report(
        self, view: RunView, sub: str, buffer: str, field: str, width: str | None, device: str
    ) -> None:
        """A camera-frame pose a receptor wrote in this step: a box under the camera and
        its outline on the image; a step that wrote nothing clears them."""
        rr = self.rr
        camera = self.camera_entity.get(device)
        if camera is None:
            return
        entity = f"{camera}/{sub}.{buffer}.{field}"
        outline = f"{camera}/image/{sub}.{buffer}.{field}"
        written = view.written(sub, buffer)
        if written is None or written.t_ms != view.t_ms:
            self.rec.log(entity, rr.Clear(recursive=False))
            self.rec.log(outline, rr.Clear(recursive=False))
            return
        pose = written.values.get(field)
        parts = to_json(pose)
        side = to_number(written.values.get(width)) if width else 0.03
        side = side if math.isfinite(side) and side > 0 else 0.03
        xyz, quat = parts.get("xyz"), parts.get("quat")
        if not isinstance(xyz, list) or not isinstance(quat, list):
            return
        label = f"{sub}: w = {side * 1000:.1f} mm"
        self.rec.log(
            entity,
            rr.Transform3D(translation=xyz, quaternion=rr.Quaternion(xyzw=quat)),
            rr.Boxes3D(
                half_sizes=[[side / 2, side / 2, side / 2]], colors=[[255, 220, 0]], labels=[label]
            ),
        )
        K = self.intrinsics.get(device)
        if K is not None:
            corners = _square(np.array(xyz, dtype=float), np.array(quat, dtype=float), side)
            uvw = corners @ K.T
            if np.all(uvw[:, 2] > 1e-6):
                uv = uvw[:, :2] / uvw[:, 2:3]
                self.rec.log(
                    outline,
                    rr.LineStrips2D(
                        [np.vstack([uv, uv[:1]])], colors=[[255, 220, 0]], labels=[label]
                    ),
                )

    def _bodies(self) -> None:
        if self.plant is None:
            return
        rr, rec = self.rr, self.rec
        bodies = self.plant.bodies()
        for name, body in bodies.items():
            if body.static and self.static_done:
                continue
            self._body(f"world/{name}", body)
        gone = {n for n in self.shown if n.startswith("world/")} - {f"world/{n}" for n in bodies}
        for entity in sorted(gone):
            rec.log(entity, rr.Clear(recursive=True))
            self.shown.discard(entity)
        self.static_done = True

    def _body(self, entity: str, body: Body) -> None:
        rr, rec = self.rr, self.rec
        static = body.static
        parts: list[Any] = [
            rr.Transform3D(
                translation=list(body.xyz), quaternion=rr.Quaternion(xyzw=list(body.quat))
            )
        ]
        if entity not in self.shown:
            self.shown.add(entity)
            if body.size is not None:
                colour = [int(round(255 * c)) for c in (body.rgb or (0.7, 0.7, 0.7))]
                rec.log(
                    entity,
                    rr.Boxes3D(
                        half_sizes=[[s / 2 for s in body.size]],
                        colors=[colour],
                        labels=[body.label] if body.label else None,
                        fill_mode="solid",
                    ),
                    static=True,
                )
            elif body.intrinsics is None:
                rec.log(entity, rr.TransformAxes3D(0.08), static=True)
            if body.intrinsics is not None and body.device:
                K = np.array(body.intrinsics, dtype=float)
                self.intrinsics[body.device] = K
                self.camera_entity[body.device] = entity
                width, height = body.image_size or (int(2 * K[0, 2]), int(2 * K[1, 2]))
                rec.log(
                    f"{entity}/image",
                    rr.Pinhole(
                        image_from_camera=K,
                        width=width,
                        height=height,
                        camera_xyz=rr.ViewCoordinates.RDF,
                        image_plane_distance=0.1,
                    ),
                    static=True,
                )
        rec.log(entity, *parts, static=static)

    def _camera_bodies(self) -> list[str]:
        """The plant's bodies that are cameras (each gets its image view), in name order."""
        if self.plant is None:
            return []
        bodies = self.plant.bodies()
        return sorted(n for n, b in bodies.items() if b.intrinsics is not None and b.device)

    def _blueprint(self, cameras: Sequence[str] = ()) -> Any:
        import rerun.blueprint as rrb

        camera = [
            rrb.Spatial2DView(origin=f"world/{name}/image", name=name)
            for name in (cameras or ["camera"])
        ]
        return rrb.Blueprint(
            rrb.Horizontal(
                rrb.Vertical(rrb.Spatial3DView(origin="world", name="cell"), *camera),
                rrb.Vertical(
                    rrb.StateTimelineView(origin="behaviours", name="behaviours"),
                    rrb.TimeSeriesView(origin="fields", name="fields"),
                    rrb.StateTimelineView(origin="fields", name="states"),
                ),
            ),
            collapse_panels=True,
        )


def _colours(n: int) -> list[list[int]]:
    return [list(behaviour_rgb(i)) for i in range(n)]


def _entity(key: str) -> str:
    """A subsystem's key as an entity path: `c1`, or `a2/c` in a system of several agents
    (each agent a branch of the tree)."""
    return key.replace(".", "/")


def _field_path(ref: FieldRef) -> str:
    return f"fields/{_entity(ref.sub)}/{ref.target}/{ref.name}" + (
        f"/{ref.component}" if ref.component else ""
    )


def _components(
    kind: str, value: Any, component: str | None
) -> list[tuple[str, list[str], list[float]]]:
    """(entity suffix, series names, numbers) of one value, as its type splits it (angles
    in degrees)."""
    k = REGISTRY.get(kind)
    if k is None or not k.components(None):
        return [("", [""], [to_number(value)])]
    columns = k.columns([value])
    numbers = k.numbers(value, len(columns))
    numbers = [
        math.degrees(v) if c in k.angles else v for c, v in zip(columns, numbers, strict=True)
    ]
    if component is not None:
        index = k.column_of(component, columns)
        return [("", [columns[index]], [numbers[index]])]
    return [
        (f"/{g.entity}" if g.entity else "", list(g.names),
         [numbers[columns.index(n)] for n in g.names])
        for g in k.plot_groups(columns)
    ]


def _camera_devices(system: ir.System) -> dict[str, str]:
    """device -> its image channel, for every device with one."""
    return {
        name: next(ch for ch, f in d.outputs.items() if f.vtype.kind == "image")
        for name, d in system.devices.items()
        if any(f.vtype.kind == "image" for f in d.outputs.values())
    }


def _square(xyz: np.ndarray, quat: np.ndarray, side: float) -> np.ndarray:
    """The four corners of a square of `side` in the x-y plane of the pose (xyz, quat)."""
    x, y, z, w = quat / (np.linalg.norm(quat) or 1.0)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    h = side / 2
    local = np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]])
    return local @ R.T + xyz
