"""Binding a spec's devices to a simulated plant: the conveyor cell.

The spec names its plant (`plant.model: conveyor_cell`), its scenario file and the cell's
parameters (`plant.params`, as `redcube.plant.CellConfig` keys); the devices' own
parameters (E1's gear ratios, R1's image size, field of view and pose) override the cell's,
so the one spec file describes the whole system. Device channels map one to one onto the
cell's interfaces: E1 takes `m_dp`, `w_e` and gives `m_c`, `w_c`; R1 gives `image`.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import ValidationError

from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec import ir
from redcube.spec.types import pose_from_yaml

if TYPE_CHECKING:
    from redcube.runtime.session import RunOptions

EFFECTOR_INPUTS = {"m_dp", "w_e"}
EFFECTOR_OUTPUTS = {"m_c", "w_c"}
RECEPTOR_OUTPUTS = {"image"}


def cell_params(system: ir.System) -> dict[str, Any]:
    """The CellConfig data the spec describes: plant.params, then the devices' parameters."""
    assert system.plant is not None
    data = copy.deepcopy(dict(system.plant.params))
    for device in system.devices.values():
        params = device.params
        if device.kind == "real_effector" and "gear_ratios" in params:
            data.setdefault("arm", {})["gear_ratios"] = params["gear_ratios"]
        if device.kind == "real_receptor":
            camera = data.setdefault("camera", {})
            for key in ("width", "height", "fov_deg", "near", "far"):
                if key in params:
                    camera[key] = params[key]
            if "pose" in params:
                camera["pose"] = _urdf_pose(params["pose"])
    return data


def _urdf_pose(data: Any) -> dict[str, list[float]]:
    import pinocchio as pin

    pose = pose_from_yaml(data)
    return {
        "xyz": [float(v) for v in pose.translation],
        "rpy": [float(v) for v in pin.rpy.matrixToRpy(pose.rotation)],
    }


def check_devices(system: ir.System) -> list[str]:
    """Problems binding the spec's devices to the cell's channels (empty when they fit)."""
    problems = []
    kinds = {
        "real_effector": (EFFECTOR_INPUTS, EFFECTOR_OUTPUTS),
        "real_receptor": (set(), RECEPTOR_OUTPUTS),
    }
    for d in system.devices.values():
        inputs, outputs = kinds[d.kind]
        if set(d.inputs) != inputs or set(d.outputs) != outputs:
            problems.append(
                f"device {d.name}: the conveyor cell's {d.kind.replace('_', ' ')} takes "
                f"{sorted(inputs) or 'nothing'} and gives {sorted(outputs)}; the spec declares "
                f"{sorted(d.inputs) or 'nothing'} and {sorted(d.outputs)}"
            )
    counts = {k: sum(d.kind == k for d in system.devices.values()) for k in kinds}
    if counts["real_effector"] > 1 or counts["real_receptor"] > 1:
        problems.append("the conveyor cell has one arm and one camera")
    return problems


class CellPlant:
    """The Plant protocol of the interpreter over a ConveyorCell."""

    def __init__(self, cell: Any, system: ir.System, video: Path | None = None) -> None:
        self.cell = cell
        self.effector = next(
            (d.name for d in system.devices.values() if d.kind == "real_effector"), None
        )
        self.receptor = next(
            (d.name for d in system.devices.values() if d.kind == "real_receptor"), None
        )
        self.cap_ms = cell.cap_tick * cell.dt_ms
        self.video = None
        if video is not None:
            from redcube.runtime.video import VideoWriter

            self.video = VideoWriter(video, cell)

    def sense(self, device: str) -> dict[str, Any] | None:
        if device == self.effector:
            return self.cell.read_effector()
        if device == self.receptor:
            image = self.cell.read_camera()
            if self.video is not None:
                self.video.frame(image)
            return None if image is None else {"image": image}
        return None

    def actuate(self, device: str, values: dict[str, Any]) -> None:
        if device == self.effector:
            self.cell.apply_effector(np.asarray(values["m_dp"], dtype=float), float(values["w_e"]))

    def advance(self) -> None:
        self.cell.step()

    @property
    def finished(self) -> bool:
        return bool(self.cell.finished)

    def progress_text(self) -> str:
        cubes = self.cell.cubes
        binned = sum(c.target and c.outcome == "binned" for c in cubes)
        return f"red cubes binned {binned}/{sum(c.target for c in cubes)}"

    def summary(self) -> dict[str, Any]:
        data = self.cell.summary()
        data.pop("time_s", None)
        data["cubes"] = [_cube(c) for c in data["cubes"]]
        return data

    def close(self) -> None:
        if self.video is not None:
            self.video.close()
        self.cell.close()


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
    out.update(
        {k: v for k, v in record.items() if k in ("yaw_deg", "lateral_m", "mass_kg", "end_s")}
    )
    return out


def make_conveyor_cell(system: ir.System, options: RunOptions) -> tuple[CellPlant, int]:
    """Build the cell the spec describes, with the scenario from the options or the spec."""
    from redcube.plant import CellConfig, ConveyorCell, load_scenario

    problems = check_devices(system)
    if problems:
        raise SpecError([Diagnostic(Location(system.file), p) for p in problems])
    scenario_path = options.scenario or (
        Path(system.plant.scenario) if system.plant and system.plant.scenario else None
    )
    scenario = load_scenario(scenario_path) if scenario_path is not None else None
    try:
        config = CellConfig.model_validate(cell_params(system))
    except ValidationError as exc:
        raise SpecError(
            [
                Diagnostic(
                    Location(system.file),
                    f"plant parameters: {e['msg']} at {'.'.join(str(x) for x in e['loc'])}",
                )
                for e in exc.errors()
            ]
        ) from None
    cell = ConveyorCell(config, scenario, seed=options.seed, gui=options.gui)
    return CellPlant(cell, system, options.video), cell.seed
