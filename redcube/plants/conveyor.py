"""The conveyor cell as a plant: the PyBullet cell of `redcube.plant` behind the contract.

Devices: the arm `E1` (a real effector: takes motor increments `m_dp` and a gripper opening
`w_e`, reports motor positions `m_c` and the measured opening `w_c`) and the camera `R1` (a
real receptor: gives `image`, its shape from R1's `width` and `height`). The spec names the
scenario file and the cell's parameters (`plant.params`, as `redcube.plant.CellConfig`
keys); the devices' own parameters (E1's robot description, R1's image size, field of view
and pose) override the cell's, so one spec file describes the whole system.

E1's `robot` is the arm's description, the one place the spec states it: `urdf`, `joints`
(the arm joints in motor order: the length of `m_dp` and `m_c`), `fingers`, `tcp` (the TCP
frame: a link, and `tcp_offset`, the TCP's pose in it), `gear_ratios`, `home` (the joint
angles at start) and `base` (its pose in the world);
the effector's blocks read the same parameter (`{device_param: robot}`).

E1's `container` is the arm's container (`pose`, `inner_size`, `wall_height`,
`wall_thickness`), its pose in the arm's frame 0, and a camera's `frame` names the arm
whose frame 0 its `pose` is in (none: the world's): so each pose is written once, where the
agent reads it too (`{device_param: E1.container.pose}`, `{device_param: R1.pose}`), in the
frame it knows them in; the plant puts them in the world through the arm's base. A pose
given both there and in `plant.params` is refused.

`plant.params.arms` and `plant.params.cameras` name several arms (each with its base pose
and its own container) and several cameras instead: every one is a device of that name,
declared like E1 and R1 and read the same way.

PyBullet is imported only when a cell is started: validating a spec costs no physics.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from redcube.errors import Diagnostic, SpecError
from redcube.plants.base import (
    Body,
    DeviceDecl,
    Plant,
    PlantRequest,
    Problem,
    SpecDevice,
    channel,
    effector,
    receptor,
)
from redcube.runtime.observe import RunView, camera_reports

ARM_PARAMS = {
    "robot": "the arm's description: urdf, joints, fingers, tcp, tcp_offset, gear_ratios, "
    "home, base, inertia",
    "container": "the arm's container: pose (in the arm's frame 0, its base frame), "
    "inner_size, wall_height, wall_thickness",
    "base": "the arm's base pose in the world (the robot description's base, given apart "
    "from it: one description shared by several arms, each with its own base)",
}
ROBOT_KEYS = {
    "urdf": "urdf_path",
    "joints": "joint_names",
    "fingers": "finger_joint_names",
    "tcp": "tcp_frame",
    "tcp_offset": "tcp_offset",
    "gear_ratios": "gear_ratios",
    "home": "home_q",
    "base": "base",
    "inertia": "inertia",
}
"""The robot description's keys, and the cell's arm settings they are."""
ARM_FIELDS = {v: k for k, v in ROBOT_KEYS.items()}
CAMERA_PARAMS = {
    "width": "image width (px)",
    "height": "image height (px)",
    "fov_deg": "vertical field of view (degrees)",
    "near": "near clipping plane (m)",
    "far": "far clipping plane (m)",
    "pose": "the optical frame in frame 0 (x right, y down, z forward)",
    "frame": "the arm whose frame 0 (its base frame) the pose is in (default: the world's)",
}
DEFAULT_IMAGE = (640, 480)


class ConveyorCellPlant(Plant):
    """The red-cube conveyor cell: arm E1 with its gripper, camera R1, belt, cubes, bin."""

    supports_gui = True
    supports_video = True
    accepts_scenario = True

    @classmethod
    def declare_devices(
        cls, params: Mapping[str, Any], spec_devices: Mapping[str, SpecDevice]
    ) -> Mapping[str, DeviceDecl]:
        from redcube.plant.config import device_names

        arms, cameras = device_names(params)
        out: dict[str, DeviceDecl] = {}
        for name in arms:
            nq = _joint_count(params, name, spec_devices.get(name))
            out[name] = effector(
                {"m_dp": channel("vector", "rad", size=nq), "w_e": channel("float", "m")},
                {"m_c": channel("vector", "rad", size=nq), "w_c": channel("float", "m")},
                params=ARM_PARAMS,
                meaning=f"the {nq}-joint arm with its two-finger gripper",
            )
        for name in cameras:
            width, height = _image_size(params, name, spec_devices.get(name))
            out[name] = receptor(
                {"image": channel("image", shape=(height, width, 3))},
                params=CAMERA_PARAMS,
                meaning="the RGB camera above the belt",
            )
        return out

    @classmethod
    def check(cls, request: PlantRequest) -> Iterable[Problem | Diagnostic]:
        config, problems = _config(request)
        if config is None or request.scenario is None:
            return problems
        from redcube.plant.scenario import cubes_reach_m, load_scenario_doc

        try:
            scenario, doc = load_scenario_doc(request.scenario)
        except SpecError as exc:
            return [*problems, *exc.diagnostics]
        reach, half = cubes_reach_m(scenario), config.belt.width / 2
        if reach > half:
            problems.append(
                doc.diag(
                    ("cubes", "lateral_m"),
                    f"cubes would reach {reach:.3f} m from the belt's centre line (largest "
                    f"lateral offset plus half the largest cube's diagonal), beyond its "
                    f"half-width {half:.3f} m",
                    hint="make the lateral offsets or the cube sizes smaller",
                )
            )
        return problems

    # -- a run -------------------------------------------------------------------------
    def __init__(self, request: PlantRequest) -> None:
        super().__init__(request)
        from redcube.plant import ConveyorCell, load_scenario

        config = cell_config(request)  # check() refused a bad one already
        scenario = load_scenario(request.scenario) if request.scenario is not None else None
        self.cell = ConveyorCell(config, scenario, seed=request.seed, gui=request.gui)
        self.arms = [name for name in self.cell.arms if name in request.devices]
        self.cameras = [name for name in self.cell.cameras if name in request.devices]
        self.arm = self.arms[0] if self.arms else None
        self.camera = self.cameras[0] if self.cameras else None
        """The camera the video shows: the first the spec uses."""
        self.video = None
        if request.video is not None:
            from redcube.plant.video import VideoWriter

            self.video = VideoWriter(request.video, self.cell, camera=self.camera or "R1")
        self._frame: tuple[np.ndarray | None] | None = None
        """The camera frame of this tick, drawn into the video once the tick's steps are
        done (so it shows what the agent made of it, and costs no step its time)."""
        self._closed = False

    @property
    def seed(self) -> int:
        return self.cell.seed

    def sense(self, device: str) -> Mapping[str, Any] | None:
        if device in self.cell.arms:
            return self.cell.read_effector(device)
        if device in self.cell.cameras:
            image = self.cell.read_camera(device)
            if self.video is not None and device == self.camera:
                self._frame = (image,)
            return None if image is None else {"image": image}
        return None

    def actuate(self, device: str, values: Mapping[str, Any]) -> None:
        if device in self.cell.arms:
            self.cell.apply_effector(
                np.asarray(values["m_dp"], dtype=float), float(values["w_e"]), device
            )

    def observe(self, view: RunView) -> None:
        """The video shows each subsystem's behaviour and what the camera's receptor
        reported (redcube/plant/overlay.py)."""
        if self.video is not None and self.camera is not None:
            subsystems = [view.subsystem(s) for s in view.subsystems]
            self.video.watch(view, camera_reports(subsystems, [self.camera]))

    def advance(self, ms: int) -> None:
        if self._frame is not None:
            self.video.frame(self._frame[0])  # type: ignore[union-attr]
            self._frame = None
        for _ in range(ms):
            self.cell.step()

    @property
    def finished(self) -> bool:
        return bool(self.cell.finished)

    def duration_ms(self) -> int | None:
        return self.cell.cap_tick * self.cell.dt_ms

    def progress_text(self) -> str:
        cubes = self.cell.cubes
        binned = sum(c.target and c.outcome == "binned" for c in cubes)
        return f"red cubes binned {binned}/{sum(c.target for c in cubes)}"

    def bodies(self) -> dict[str, Body]:
        """Ground truth for viewers: the TCP, every cube still simulated (a binned one
        stays where it lies), and, static, the camera, the belt's top and the container."""
        cell = self.cell
        several = len(cell.arms) > 1
        out = {}
        for name in cell.arms:
            position, rotation = cell.tcp_pose(name)
            key, label = (f"tcp/{name}", f"TCP {name}") if several else ("tcp", "TCP")
            out[key] = Body(_xyz(position), _quat(rotation), label=label)
        for record in cell.cubes:
            pose = cell.cube_pose(record.id)
            if pose is not None:
                side = float(record.size_m)
                out[f"cubes/{record.id}"] = Body(
                    _xyz(pose[0]),
                    _quat(pose[1]),
                    (side, side, side),
                    tuple(float(c) for c in record.rgb),
                    f"{record.id} {record.color}",
                )
        for name in self.cameras:
            position, rotation = cell.camera_pose(name)
            cfg = cell.cameras[name].cfg
            intrinsics = cell.camera_intrinsics(name)
            out["camera" if len(cell.cameras) == 1 else f"camera/{name}"] = Body(
                _xyz(position),
                _quat(rotation),
                label=name,
                intrinsics=tuple(tuple(float(v) for v in row) for row in intrinsics),
                image_size=(cfg.width, cfg.height),
                device=name,
                static=True,
            )
        belt = cell.config.belt
        top = np.array(belt.pose.xyz) - np.array([0.0, 0.0, belt.slat_thickness / 2])
        out["belt"] = Body(
            _xyz(top),
            _quat(belt.pose.rotation()),
            (belt.length, belt.width, belt.slat_thickness),
            (0.35, 0.35, 0.38),
            "belt",
            static=True,
        )
        for name, (_, box) in cell.config.arm_layout().items():
            floor = np.array(box.pose.xyz) - np.array([0.0, 0.0, box.wall_thickness / 2])
            key, label = (
                (f"container/{name}", f"container of {name} (floor)")
                if several
                else ("container", "container (floor)")
            )
            out[key] = Body(
                _xyz(floor),
                _quat(box.pose.rotation()),
                (box.inner_size[0], box.inner_size[1], box.wall_thickness),
                (0.55, 0.4, 0.25),
                label,
                static=True,
            )
        return out

    def summary(self) -> dict[str, Any]:
        data = self.cell.summary()
        data["cubes"] = [_cube(c) for c in data["cubes"]]
        return data

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            if self.video is not None:
                self.video.close()
        finally:
            self.cell.close()


def _xyz(v: Any) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _quat(rotation: Any) -> tuple[float, float, float, float]:
    """x, y, z, w of a 3x3 rotation."""
    import pinocchio as pin

    q = pin.Quaternion(np.asarray(rotation, dtype=float)).coeffs()
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def _int_or(value: Any, default: int) -> int:
    return value if isinstance(value, int) and not isinstance(value, bool) else default


def _image_size(params: Mapping[str, Any], name: str, device: SpecDevice | None) -> tuple[int, int]:
    """A camera's image (width, height): its device's parameters, else the cell's."""
    width, height = DEFAULT_IMAGE
    cameras = params.get("cameras")
    entry = cameras.get(name) if isinstance(cameras, Mapping) else params.get("camera")
    for source in (entry, device.params if device is not None else None):
        if isinstance(source, Mapping):
            width = _int_or(source.get("width"), width)
            height = _int_or(source.get("height"), height)
    return width, height


def _joint_count(params: Mapping[str, Any], name: str, device: SpecDevice | None) -> int:
    """An arm's joints: its device's robot description's, else the cell's, else six."""
    from redcube.plant.config import JOINT_NAMES

    arms = params.get("arms")
    entry = arms.get(name) if isinstance(arms, Mapping) else params.get("arm")
    count = len(JOINT_NAMES)
    if isinstance(entry, Mapping) and isinstance(entry.get("joint_names"), list):
        count = len(entry["joint_names"]) or count
    robot = device.params.get("robot") if device is not None else None
    if isinstance(robot, Mapping) and isinstance(robot.get("joints"), list):
        count = len(robot["joints"]) or count
    return count


def cell_params(request: PlantRequest) -> dict[str, Any]:
    """The CellConfig data the spec describes: plant.params, then the devices' parameters."""
    from redcube.plant.config import device_names

    data = copy.deepcopy(dict(request.params))
    arm_names, camera_names = device_names(data)
    for name in arm_names:
        arm = request.devices.get(name)
        robot = arm.params.get("robot") if arm is not None else None
        settings = {
            **(
                {ROBOT_KEYS.get(k, f"robot.{k}"): v for k, v in robot.items()}
                if isinstance(robot, Mapping)
                else {}
            ),
            **({"base": arm.params["base"]} if arm is not None and "base" in arm.params else {}),
        }
        entry = _entry(data, "arms", name, "arm") if settings else None
        if entry is not None:
            entry.update(copy.deepcopy(settings))
    for name in arm_names:
        arm = request.devices.get(name)
        container = arm.params.get("container") if arm is not None else None
        if not isinstance(container, Mapping):
            continue
        entry = _entry(data, "arms", name, "container")
        if entry is not None and "arms" in data:
            entry = entry.setdefault("container", {})
        if isinstance(entry, dict):
            entry.update(copy.deepcopy(dict(container)))
    for name in camera_names:
        device = request.devices.get(name)
        if device is None:
            continue
        entry = _entry(data, "cameras", name, "camera")
        if entry is None:
            continue
        for key in CAMERA_PARAMS:
            if key in device.params:
                entry[key] = device.params[key]
    return data


def _entry(data: dict[str, Any], many: str, name: str, one: str) -> dict[str, Any] | None:
    """The cell parameters' entry of one arm or camera (made if missing), None if the
    parameters there are not a mapping (the validation says so)."""
    if many in data:
        entries = data[many]
        entry = entries.get(name) if isinstance(entries, dict) else None
        if entry is None and isinstance(entries, dict):
            entry = entries[name] = {}
    else:
        entry = data.setdefault(one, {})
    return entry if isinstance(entry, dict) else None


def cell_config(request: PlantRequest) -> Any:
    """The cell's configuration (`redcube.plant.CellConfig`) the spec describes: its
    `plant.params` and its devices' parameters, every pose in the world; ValueError with
    the problems when there are any (`check` locates them)."""
    config, problems = _config(request)
    if config is None:
        raise ValueError("; ".join(p.message for p in problems))
    return config


def _config(request: PlantRequest) -> tuple[Any, list[Problem | Diagnostic]]:
    """The cell's configuration, or None and the problems located in the spec."""
    from pydantic import ValidationError

    from redcube.plant.config import CellConfig, layout_problems, placement_problems

    problems: list[Problem | Diagnostic] = []
    for loc, message, key, hint in layout_problems(request.params):
        problems.append(Problem(("plant", "params", *loc), message, hint, key=key))
    problems += _given_twice(request)
    if problems:
        return None, problems
    data = cell_params(request)
    entries = _camera_entries(data)
    for name, camera, at in entries:
        if isinstance(camera, dict) and "pose" in camera:
            try:
                camera["pose"] = _urdf_pose(camera["pose"])
            except ValueError as exc:
                device = request.devices.get(name)
                where = (
                    ("devices", name, "params", "pose")
                    if device is not None and "pose" in device.params
                    else ("plant", "params", *at, "pose")
                )
                problems.append(Problem(where, f"camera pose: {exc}"))
                return None, problems
    for name, arm, at in _arm_entries(data):
        for key, robot_key in (("base", "base"), ("tcp_offset", "tcp_offset")):
            if not isinstance(arm, dict) or not isinstance(arm.get(key), dict | str):
                continue
            try:
                arm[key] = _urdf_pose(arm[key])
            except ValueError as exc:
                device = request.devices.get(name)
                robot = device.params.get("robot") if device is not None else None
                where = (
                    ("devices", name, "params", key)
                    if device is not None and key == "base" and "base" in device.params
                    else ("devices", name, "params", "robot", robot_key)
                    if isinstance(robot, Mapping) and robot_key in robot
                    else ("plant", "params", *at, key)
                )
                problems.append(Problem(where, f"arm {robot_key}: {exc}"))
                return None, problems
    problems += _into_the_world(request, data)
    if problems:
        return None, problems
    bad = _non_finite(data)
    if bad is not None:
        problems.append(Problem(_spec_path(request, bad), "a number here is not finite"))
        return None, problems
    try:  # strictly, as JSON: a number is a number, not text or a boolean
        config = CellConfig.model_validate_json(json.dumps(data), strict=True)
    except ValidationError as exc:
        for e in exc.errors():
            problems.append(Problem(_spec_path(request, tuple(e["loc"])), _message(e)))
        return None, problems
    for loc, message in placement_problems(config):
        problems.append(
            Problem(
                _spec_path(request, loc),
                message,
                hint="move the arm's base further from the other arm or the container",
            )
        )
    return (None if problems else config), problems


def _given_twice(request: PlantRequest) -> list[Problem]:
    """A container's or a camera's setting given in its device's parameters and in the
    cell's too: refused (the device's is the one the design reads)."""
    from redcube.plant.config import device_names

    params = request.params
    arm_names, camera_names = device_names(params)
    out: list[Problem] = []
    for names, many, one, key, keys in (
        (arm_names, "arms", "container", "container", None),
        (camera_names, "cameras", "camera", None, ("pose", "frame")),
    ):
        for name in names:
            device = request.devices.get(name)
            mine = (
                device.params.get(key)
                if key and device is not None
                else (device.params if device is not None else None)
            )
            entries = params.get(many)
            if isinstance(entries, Mapping):
                at: tuple[str, ...] = (many, name)
                cell = entries.get(name)
                if key and isinstance(cell, Mapping):
                    cell, at = cell.get(key), (*at, key)
            else:
                at, cell = (one,), params.get(one)
            if not isinstance(mine, Mapping) or not isinstance(cell, Mapping):
                continue
            for k in keys or mine:
                if k in mine and k in cell:
                    spot = ("devices", name, "params", *((key,) if key else ()), k)
                    out.append(
                        Problem(
                            spot,
                            f"{name}'s {key + ' ' if key else ''}{k} is given twice: here and "
                            f"in plant.params.{'.'.join((*at, k))}",
                            hint="give it once, in the device's parameters (the design reads "
                            "it there)",
                        )
                    )
    for name in arm_names:
        device = request.devices.get(name)
        if device is None or "base" not in device.params:
            continue
        robot = device.params.get("robot")
        entries = params.get("arms")
        many = isinstance(entries, Mapping)
        cell = entries.get(name) if many else params.get("arm")
        cell_at = f"arms.{name}" if many else "arm"
        elsewhere = [
            text
            for text, given in (
                (
                    f"in {name}'s robot description (robot.base)",
                    isinstance(robot, Mapping) and "base" in robot,
                ),
                (
                    f"in plant.params.{cell_at}.base",
                    isinstance(cell, Mapping) and "base" in cell,
                ),
            )
            if given
        ]
        if elsewhere:
            out.append(
                Problem(
                    ("devices", name, "params", "base"),
                    f"{name}'s base is given twice: here and {elsewhere[0]}",
                    hint="give it once (the device's base, or its robot description's)",
                )
            )
    return out


def _into_the_world(request: PlantRequest, data: dict[str, Any]) -> list[Problem]:
    """The poses written in an arm's frame 0 put in the world through the arm's base (bases
    and camera poses already in URDF form): a container of the arm's device parameters, a
    camera whose `frame` names an arm."""
    bases = {
        name: arm.get("base", "identity") if isinstance(arm, dict) else "identity"
        for name, arm, _ in _arm_entries(data)
    }
    out: list[Problem] = []
    for name, arm, _ in _arm_entries(data):
        device = request.devices.get(name)
        mine = device.params.get("container") if device is not None else None
        box = (
            arm.get("container")
            if isinstance(arm, dict) and "arms" in data
            else data.get("container")
        )
        if not isinstance(mine, Mapping) or "pose" not in mine or not isinstance(box, dict):
            continue
        try:
            box["pose"] = _in_world(bases[name], box["pose"])
        except ValueError as exc:
            where = ("devices", name, "params", "container", "pose")
            out.append(Problem(where, f"container pose: {exc}"))
    entries = _camera_entries(data)
    for name, camera, at in entries:
        if not isinstance(camera, dict) or "frame" not in camera:
            continue
        frame = camera.pop("frame")
        device = request.devices.get(name)
        where = (
            ("devices", name, "params", "frame")
            if device is not None and "frame" in device.params
            else ("plant", "params", *at, "frame")
        )
        if not isinstance(frame, str) or frame not in bases:
            from redcube.spec.source import did_you_mean

            shown = frame if isinstance(frame, str) else json.dumps(frame)[:40]
            out.append(
                Problem(
                    where,
                    f"camera {name}'s pose is given in the frame of '{shown}', which is not an "
                    "arm of the cell",
                    hint=(did_you_mean(frame, bases) if isinstance(frame, str) else None)
                    or f"its arms: {', '.join(bases)}",
                )
            )
            continue
        if "pose" in camera:
            camera["pose"] = _in_world(bases[frame], camera["pose"])
    return out


def _in_world(base: Any, local: Any) -> dict[str, list[float]]:
    """A pose given in an arm's frame 0, in the world: base · local (ValueError: bad pose)."""
    import pinocchio as pin

    from redcube.spec.types import pose_from_yaml

    world = pose_from_yaml(base) * pose_from_yaml(local)
    return {  # + 0.0: no -0.0
        "xyz": [float(v) + 0.0 for v in world.translation],
        "rpy": [float(v) + 0.0 for v in pin.rpy.matrixToRpy(world.rotation)],
    }


def _camera_entries(data: dict[str, Any]) -> list[tuple[str, Any, tuple[str, ...]]]:
    """Each camera of the cell's parameters as (device name, its entry, where it is in
    plant.params): the entries of `cameras`, or the one `camera` (R1's)."""
    cameras = data.get("cameras")
    if isinstance(cameras, dict):
        return [(name, c, ("cameras", name)) for name, c in cameras.items()]
    return [("R1", data.get("camera"), ("camera",))]


def _arm_entries(data: dict[str, Any]) -> list[tuple[str, Any, tuple[str, ...]]]:
    """(device name, cell parameters, where in plant.params) of every arm."""
    arms = data.get("arms")
    if isinstance(arms, dict):
        return [(name, a, ("arms", name)) for name, a in arms.items()]
    return [("E1", data.get("arm"), ("arm",))]


def _non_finite(data: Any, at: tuple[Any, ...] = ()) -> tuple[Any, ...] | None:
    """Where the first NaN or infinity in the data is, or None."""
    if isinstance(data, float) and not math.isfinite(data):
        return at
    items = (
        data.items()
        if isinstance(data, dict)
        else enumerate(data)
        if isinstance(data, list)
        else ()
    )
    for key, value in items:
        found = _non_finite(value, (*at, key))
        if found is not None:
            return found
    return None


def _spec_path(request: PlantRequest, loc: tuple[Any, ...]) -> tuple[str | int, ...]:
    """Where in the spec a CellConfig error comes from: a device parameter or plant.params."""
    if loc[:1] == ("camera",) and len(loc) > 1 and loc[1] in CAMERA_PARAMS:
        device = request.devices.get("R1")
        if device is not None and loc[1] in device.params:
            return ("devices", "R1", "params", *loc[1:])
    if loc[:1] == ("cameras",) and len(loc) > 2 and loc[2] in CAMERA_PARAMS:
        device = request.devices.get(str(loc[1]))
        if device is not None and loc[2] in device.params:
            return ("devices", str(loc[1]), "params", *loc[2:])
    arm = (
        ("E1", loc[1:])
        if loc[:1] == ("arm",) and len(loc) > 1
        else (str(loc[1]), loc[2:])
        if loc[:1] == ("arms",) and len(loc) > 2
        else None
    )
    if arm is not None:
        name, rest = arm
        device = request.devices.get(name)
        robot = device.params.get("robot") if device is not None else None
        key = ARM_FIELDS.get(str(rest[0]), str(rest[0]).removeprefix("robot."))
        if device is not None and key == "base" and "base" in device.params:
            return ("devices", name, "params", "base", *rest[1:])
        if isinstance(robot, Mapping) and key in robot:
            return ("devices", name, "params", "robot", key, *rest[1:])
    return ("plant", "params", *loc)


def _message(error: Mapping[str, Any]) -> str:
    where = ".".join(str(x) for x in error["loc"])
    from redcube.spec.source import type_message

    text = type_message(str(error.get("type")), error.get("input")) or str(error["msg"])
    text = text.removeprefix("Value error, ")
    if error.get("type") == "extra_forbidden":
        if ".robot." in f".{where}":
            key = where.split("robot.", 1)[1]
            return f"the robot description has no key '{key}' (it has {', '.join(ROBOT_KEYS)})"
        return f"the conveyor cell has no parameter '{where}'"
    return f"cell parameter {where}: {text}"


def _urdf_pose(data: Any) -> dict[str, list[float]]:
    import pinocchio as pin

    from redcube.spec.types import pose_from_yaml

    pose = pose_from_yaml(data)
    return {
        "xyz": [float(v) for v in pose.translation],
        "rpy": [float(v) for v in pin.rpy.matrixToRpy(pose.rotation)],
    }


def _cube(record: dict[str, Any]) -> dict[str, Any]:
    """A cube's record under the report's names."""
    out = {
        "id": record["id"],
        "color": record["color"],
        "target": record["target"],
        "size_m": record["size_m"],
        "outcome": record["outcome"],
        "t_spawn_s": record["spawn_s"],
        "t_grasp_s": record["grasp_s"],
        "t_release_s": record["release_s"],
        "grasp_error_mm": record["grasp_error_mm"],
    }
    kept = (
        "yaw_deg",
        "lateral_m",
        "mass_kg",
        "belt_speed_mps",
        "end_s",
        "grasped_by",
        "binned_by",
        "shared",
    )
    out.update({k: v for k, v in record.items() if k in kept})
    return out
