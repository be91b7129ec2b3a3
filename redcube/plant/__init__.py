"""The plant: a deterministic, headless PyBullet conveyor cell (arm, gripper, belt, cubes,
container, camera) behind the two device interfaces the agent may use.

The names below are imported on first use, so that reading the cell's configuration or a
scenario (as `redcube validate` does) does not load PyBullet.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_EXPORTS = {
    "ConveyorCell": "redcube.plant.cell",
    "CellConfig": "redcube.plant.config",
    "CubeRecord": "redcube.plant.cubes",
    "Scenario": "redcube.plant.scenario",
    "load_scenario": "redcube.plant.scenario",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'redcube.plant' has no attribute {name!r}")
