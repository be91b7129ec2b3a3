"""The plant: a deterministic, headless PyBullet conveyor cell (arm, gripper, belt, cubes,
container, camera) behind the two device interfaces the agent may use."""

from redcube.plant.cell import ConveyorCell
from redcube.plant.config import CellConfig
from redcube.plant.cubes import CubeRecord
from redcube.plant.scenario import Scenario, load_scenario

__all__ = ["CellConfig", "ConveyorCell", "CubeRecord", "Scenario", "load_scenario"]
