"""The belt carries cubes at exactly the commanded speed, which follows the scenario."""

from __future__ import annotations

import numpy as np
import pytest
from cell_scenarios import RED, SpeedSchedule
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.plant import CellConfig, Scenario
from redcube.plant.belt import BeltSpeed, _reflect
from redcube.plant.scenario import SpeedProfile


def _belt_run(make_cell, size: float, profile: dict, steps: int, carrier: str = "box"):
    scenario = Scenario.model_validate(
        {
            "duration_s": 0.001,
            "belt": {"speed_mps": profile},
            "cubes": {"sizes_m": (size,), "lateral_m": (0.0, 0.0), "colors": (RED,)},
        }
    )
    cell = make_cell(scenario, CellConfig.model_validate({"belt": {"carrier": carrier}}))
    for _ in range(200):  # let the new cube settle on the belt
        cell.step()
    speeds, positions = [], []
    for _ in range(steps):
        speeds.append(cell.belt_speed)
        cell.step()
        positions.append(cell.cube_pose(0)[0])
    return cell, np.array(speeds), np.array(positions)


def _speed_error(speeds: np.ndarray, positions: np.ndarray, window: int = 10) -> np.ndarray:
    """Cube speed (from its displacement over `window` steps) minus the commanded speed."""
    moved = np.linalg.norm(np.diff(positions[::window], axis=0), axis=1) / (window * 1e-3)
    commanded = speeds[1 : 1 + window * len(moved)].reshape(-1, window).mean(axis=1)
    return moved - commanded


@pytest.mark.parametrize("carrier", ["box", "slats"])
@pytest.mark.parametrize("size", [0.03, 0.06])
def test_cube_speed_error_below_0_03_mm_per_s_through_a_speed_change(
    make_cell, size, carrier
) -> None:
    profile = {"profile": "steps", "min": 0.05, "max": 0.10, "period_s": 1.5, "accel_mps2": 0.2}
    _, speeds, positions = _belt_run(make_cell, size, profile, 4000, carrier)
    assert np.ptp(speeds) > 0.02, "the profile should have changed speed in this window"
    assert np.abs(_speed_error(speeds, positions)).max() < 0.03e-3
    assert np.ptp(positions[:, 1]) < 0.5e-3  # no lateral drift
    assert np.ptp(positions[:, 2]) < 0.5e-3  # no rocking


@pytest.mark.parametrize("carrier", ["box", "slats"])
def test_cubes_stop_and_start_with_the_belt(make_cell, carrier) -> None:
    scenario = Scenario.model_validate(
        {"duration_s": 0.001, "cubes": {"sizes_m": (0.04,), "colors": (RED,)}}
    )
    cell = make_cell(scenario, CellConfig.model_validate({"belt": {"carrier": carrier}}))
    for _ in range(200):
        cell.step()
    ramp = list(np.linspace(cell.belt_speed, 0.0, 300))
    cell.speed = SpeedSchedule([*ramp, *[0.0] * 700, *np.linspace(0.0, 0.08, 400), *[0.08] * 600])
    cell.belt.set_speed(cell.speed.value)
    speeds, positions = [], []
    for _ in range(2000):
        speeds.append(cell.belt_speed)
        cell.step()
        positions.append(cell.cube_pose(0)[0])
    speeds, positions = np.array(speeds), np.array(positions)
    assert np.abs(_speed_error(speeds, positions)).max() < 0.03e-3
    stopped = positions[400:1000, 0]
    assert np.ptp(stopped) < 1e-6  # standing still while the belt stands still
    assert positions[-1, 0] - positions[1000, 0] == pytest.approx(
        speeds[1001:].sum() * 1e-3, abs=1e-5
    )


@pytest.mark.parametrize("carrier", ["box", "slats"])
def test_slats_wrap_and_keep_the_surface_continuous(make_cell, carrier) -> None:
    import pybullet as p

    cell, _, positions = _belt_run(
        make_cell, 0.045, {"profile": "constant", "value": 0.1}, 3000, carrier
    )
    assert positions[-1, 0] - positions[0, 0] == pytest.approx(0.3, abs=1e-4)
    belt = cell.belt
    assert belt.travel > 2 * belt.pitch  # several slats have wrapped around
    belt.sync_slats()  # the drawn slats of the box carrier are placed when drawn
    drawn = belt.drawn_slats()
    offsets = belt.slat_offsets()  # the layout the composited camera uses
    along = [belt.along(centre) for centre, _ in drawn]
    assert np.allclose(along, np.sort(offsets), atol=1e-9)
    assert [shade for _, shade in drawn] == [i % 2 for i in np.argsort(offsets)]
    assert np.allclose(np.diff(along), belt.pitch, atol=1e-6)
    heights = [centre[2] for centre, _ in drawn]
    assert np.allclose(heights, belt.top - cell.config.belt.slat_thickness / 2)
    if carrier == "box":  # the carrier stays where the belt is
        box = p.getBasePositionAndOrientation(belt.box, physicsClientId=cell.client)[0]
        assert np.allclose(box, np.array(cell.config.belt.pose.xyz) - [0, 0, 0.01], atol=1e-12)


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
