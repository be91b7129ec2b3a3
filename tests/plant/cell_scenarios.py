"""Scenario builders the plant tests share (a module of its own name: `from conftest import`
finds whichever conftest.py another folder's tests imported first)."""

from __future__ import annotations

from typing import Any

from redcube.plant import Scenario

RED = {"name": "red", "rgb": [0.85, 0.10, 0.10], "target": True}


def one_cube_scenario(size: float, speed: float = 0.05, **cubes: Any) -> Scenario:
    """A scenario that spawns exactly one red cube of the given size at t = 0."""
    spec = {"sizes_m": [size], "colors": [RED], **cubes}
    return Scenario.model_validate(
        {
            "duration_s": 0.5,
            "belt": {"speed_mps": {"profile": "constant", "value": speed}},
            "cubes": spec,
        }
    )


class SpeedSchedule:
    """A belt drive given step by step: each step takes the next speed, then the last one
    stays (a belt that slows, stops and starts again as the list says)."""

    def __init__(self, speeds: list[float]) -> None:
        self.speeds = list(speeds)
        self.value = self.speeds[0]

    def advance(self, dt: float) -> float:
        self.value = self.speeds.pop(0) if self.speeds else self.value
        return self.value
