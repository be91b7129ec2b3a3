"""The real effector: increments in motor radians, gear ratios, limits, the opening."""

from __future__ import annotations

import numpy as np
import pytest

from redcube.plant import CellConfig, Scenario

QUIET = Scenario.model_validate({"duration_s": 0.001})


def test_motor_positions_are_joint_angles_times_gear(make_cell) -> None:
    config = CellConfig.model_validate({"arm": {"gear_ratios": [100, 80, 60, 50, 40, 30]}})
    cell = make_cell(QUIET, config)
    m_c = cell.read_effector()["m_c"]
    assert m_c.shape == (6,)
    assert np.allclose(m_c / np.array([100, 80, 60, 50, 40, 30]), config.arm.home_q, atol=1e-4)
    assert cell.read_effector()["w_c"] == pytest.approx(0.085, abs=1e-4)


def test_increments_take_effect_from_the_next_step_and_accumulate(make_cell) -> None:
    cell = make_cell(QUIET)
    start = cell.read_effector()["m_c"]
    step = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 5.0])  # 0.05 rad on wrist 3
    cell.apply_effector(step, 0.085)
    assert np.allclose(cell.read_effector()["m_c"], start)
    for _ in range(300):
        cell.step()
    assert cell.read_effector()["m_c"][5] - start[5] == pytest.approx(5.0, abs=0.01)
    cell.apply_effector(step, 0.085)
    cell.apply_effector(step, 0.085)
    for _ in range(300):
        cell.step()
    assert cell.read_effector()["m_c"][5] - start[5] == pytest.approx(15.0, abs=0.01)


def test_joint_speed_limit_is_respected(make_cell) -> None:
    cell = make_cell(QUIET)
    gear = np.array(cell.config.arm.gear_ratios)
    cell.apply_effector(np.array([1.0, 0, 0, 0, 0, 0]) * gear, 0.085)  # ask for 1 rad at once
    angles = []
    for _ in range(500):
        cell.step()
        angles.append(cell.read_effector()["m_c"][0] / gear[0])
    speed = np.abs(np.diff(angles)) / 1e-3
    assert speed.max() < np.pi * 1.05
    assert angles[-1] - angles[0] == pytest.approx(1.0 - np.pi * 1e-3, abs=0.01)


def test_joint_limits_clamp_the_command(make_cell) -> None:
    cell = make_cell(QUIET)
    gear = cell.config.arm.gear_ratios[2]
    cell.apply_effector(np.array([0, 0, 10.0 * gear, 0, 0, 0]), 0.085)  # far past the elbow limit
    assert cell.arm.q_cmd[2] == pytest.approx(cell.config.arm.home_q[2])  # applied on step
    cell.step()
    assert cell.arm.q_cmd[2] == pytest.approx(np.pi)


def test_opening_is_commanded_in_metres_and_measured(make_cell) -> None:
    cell = make_cell(QUIET)
    cell.apply_effector(np.zeros(6), 0.04)
    for _ in range(400):
        cell.step()
    assert cell.read_effector()["w_c"] == pytest.approx(0.04, abs=2e-4)
    cell.apply_effector(np.zeros(6), 0.5)  # beyond the maximum: clamped
    for _ in range(400):
        cell.step()
    assert cell.read_effector()["w_c"] == pytest.approx(0.085, abs=2e-4)


def test_non_finite_command_is_refused(make_cell) -> None:
    cell = make_cell(QUIET)
    with pytest.raises(ValueError):
        cell.apply_effector(np.array([np.nan, 0, 0, 0, 0, 0]), 0.05)


@pytest.mark.parametrize(
    "m_dp, w_e",
    [
        ([0.0, 0.0, float("nan"), 0.0, 0.0, 0.0], 0.05),
        ([0.0, float("inf"), 0.0, 0.0, 0.0, 0.0], 0.05),
        ([0.0] * 6, float("nan")),
        ([0.0] * 6, float("-inf")),
    ],
)
def test_a_command_that_is_not_finite_is_refused_and_changes_nothing(make_cell, m_dp, w_e):
    cell = make_cell(QUIET)
    before = cell.read_effector()["m_c"]
    with pytest.raises(ValueError, match="must be finite"):
        cell.apply_effector(np.array(m_dp), w_e)
    cell.apply_effector(np.zeros(6), 0.05)  # a finite one is taken
    for _ in range(50):
        cell.step()
    assert np.allclose(cell.read_effector()["m_c"], before, atol=1e-3)
