"""The belt carries cubes at exactly the commanded speed, which follows the scenario."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RED
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.plant import Scenario
from redcube.plant.belt import BeltSpeed, _reflect
from redcube.plant.scenario import SpeedProfile


def _belt_run(make_cell, size: float, profile: dict, steps: int):
    scenario = Scenario.model_validate(
        {
            "duration_s": 0.001,
            "belt": {"speed_mps": profile},
            "cubes": {"sizes_m": [size], "lateral_m": [0.0, 0.0], "colors": [RED]},
        }
    )
    cell = make_cell(scenario)
    for _ in range(200):  # let the new cube settle on the slats
        cell.step()
    speeds, positions = [], []
    for _ in range(steps):
        speeds.append(cell.belt_speed)
        cell.step()
        positions.append(cell.cube_pose(0)[0])
    return cell, np.array(speeds), np.array(positions)


@pytest.mark.parametrize("size", [0.03, 0.06])
def test_cube_speed_error_below_half_a_mm_per_s_through_a_speed_change(make_cell, size) -> None:
    profile = {"profile": "steps", "min": 0.05, "max": 0.10, "period_s": 1.5, "accel_mps2": 0.2}
    _, speeds, positions = _belt_run(make_cell, size, profile, 4000)
    assert np.ptp(speeds) > 0.02, "the profile should have changed speed in this window"
    window = 10  # ms; cube speed from displacement over 10 steps
    moved = np.linalg.norm(np.diff(positions[::window], axis=0), axis=1) / (window * 1e-3)
    commanded = speeds[1 : 1 + window * len(moved)].reshape(-1, window).mean(axis=1)
    assert np.abs(moved - commanded).max() < 0.5e-3
    assert np.ptp(positions[:, 1]) < 0.5e-3  # no lateral drift
    assert np.ptp(positions[:, 2]) < 0.5e-3  # no rocking


def test_slats_wrap_and_keep_the_surface_continuous(make_cell) -> None:
    import pybullet as p

    cell, _, positions = _belt_run(make_cell, 0.045, {"profile": "constant", "value": 0.1}, 3000)
    assert positions[-1, 0] - positions[0, 0] == pytest.approx(0.3, abs=1e-4)
    belt = cell.belt
    assert belt.travel > 2 * belt.pitch  # several slats have wrapped around
    where = [p.getBasePositionAndOrientation(s, physicsClientId=cell.client)[0] for s in belt.slats]
    along = np.sort([belt.along(w) for w in where])
    assert np.allclose(np.diff(along), belt.pitch, atol=1e-6)
    assert np.allclose([w[2] for w in where], belt.top - cell.config.belt.slat_thickness / 2)


@pytest.mark.parametrize("kind", ["random_walk", "sine", "steps"])
def test_profiles_stay_in_range_and_respect_the_drive_limit(kind: str) -> None:
    profile = SpeedProfile(profile=kind, min=0.05, max=0.10, period_s=1.0, step_mps=0.03)
    speed = BeltSpeed(profile, np.random.default_rng(3))
    values = np.array([speed.advance(0.001) for _ in range(30000)])
    assert values.min() >= 0.05 - 1e-12 and values.max() <= 0.10 + 1e-12
    assert np.abs(np.diff(values)).max() <= profile.accel_mps2 * 0.001 + 1e-12
    assert np.ptp(values) > 0.02


def test_profile_depends_only_on_the_generator() -> None:
    profile = SpeedProfile()
    a = BeltSpeed(profile, np.random.default_rng(5))
    b = BeltSpeed(profile, np.random.default_rng(5))
    c = BeltSpeed(profile, np.random.default_rng(6))
    va = [a.advance(0.001) for _ in range(10000)]
    assert va == [b.advance(0.001) for _ in range(10000)]
    assert va != [c.advance(0.001) for _ in range(10000)]


@settings(max_examples=200, deadline=None)
@given(st.floats(-10, 10), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_reflect_lands_in_the_interval(value: float, a: float, b: float) -> None:
    lo, hi = min(a, b), max(a, b)
    assert lo - 1e-12 <= _reflect(value, lo, hi) <= hi + 1e-12
