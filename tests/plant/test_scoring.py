"""Outcomes: missed cubes, dropped cubes, the time cap, the summary."""

from __future__ import annotations

import numpy as np
import pybullet as p
from cell_scenarios import one_cube_scenario
from scripted import Servo, approach, yaw_rotation

from redcube.plant import Scenario


def test_an_unpicked_cube_is_missed_and_removed(make_cell) -> None:
    cell = make_cell(one_cube_scenario(0.04, speed=0.1))
    while not cell.finished:
        cell.step()
    (record,) = cell.cubes
    assert record.outcome == "missed" and record.final
    assert record.grasp_s is None and record.grasp_error_mm is None
    assert 10.4 < record.end_s < 11.5  # 1.04 m of belt left at 0.1 m/s, then a fall and a rest
    assert cell.cube_pose(0) is None  # taken out of the simulation
    summary = cell.summary()
    assert (summary["targets_spawned"], summary["targets_missed"]) == (1, 1)
    assert summary["finished"] and summary["cubes"][0]["outcome"] == "missed"


def test_a_cube_lifted_and_let_go_off_target_is_dropped(make_cell) -> None:
    cell = make_cell(one_cube_scenario(0.05, speed=0.05, yaw_deg=[0, 0], lateral_m=[0, 0]))
    servo = Servo(cell)
    while not cell.cubes or cell.cube_pose(0)[0][0] < -0.40:
        servo.hold(1)
    rot = yaw_rotation(0.0)
    approach(servo, 0, np.zeros(3), rot)
    servo.opening = 0.04
    servo.hold(400, cell.belt.direction * cell.belt_speed)
    for _ in range(400):  # lift 12 cm beside the belt, away from the container
        servo.step_toward(np.array([-0.25, 0.15, 0.25]), rot, np.zeros(3))
    assert cell.cubes[0].grasp_s is not None and cell.cubes[0].release_s is None
    servo.opening = 0.085
    servo.hold(1500)
    record = cell.cubes[0]
    assert record.outcome == "dropped" and record.final
    assert record.release_s is not None and record.release_s > record.grasp_s


def test_a_cube_still_in_the_hand_at_the_cap_is_held(make_cell) -> None:
    cell = make_cell(one_cube_scenario(0.035, speed=0.08, yaw_deg=[0, 0], lateral_m=[0, 0]))
    servo = Servo(cell)
    while not cell.cubes or cell.cube_pose(0)[0][0] < -0.40:
        servo.hold(1)
    rot = yaw_rotation(0.0)
    approach(servo, 0, np.zeros(3), rot)
    servo.opening = 0.025
    servo.hold(400, cell.belt.direction * cell.belt_speed)
    for _ in range(300):
        servo.step_toward(servo.tcp().translation + np.array([0, 0, 0.002]), rot, np.zeros(3))
    cell.scorer.stop(cell.time_s)  # what step() does when the cap is reached
    assert cell.cubes[0].outcome == "held" and cell.cubes[0].final


def test_the_time_cap_scores_what_is_left(make_cell) -> None:
    scenario = Scenario.model_validate(
        {"duration_s": 1.0, "belt": {"speed_mps": {"profile": "constant", "value": 0.01}}}
    )
    cell = make_cell(scenario)
    while not cell.finished:
        cell.step()
    assert cell.tick == cell.cap_tick == 31_000
    assert [c.outcome for c in cell.cubes] == ["on_belt"]
    assert all(c.final for c in cell.cubes)
    tick = cell.tick
    cell.step()  # stepping a finished cell does nothing
    assert cell.tick == tick


def test_cells_are_independent(make_cell) -> None:
    a = make_cell(one_cube_scenario(0.04))
    b = make_cell(one_cube_scenario(0.06))
    for _ in range(100):
        a.step()
    assert a.client != b.client
    assert b.tick == 0 and not b.cubes
    assert p.getNumBodies(physicsClientId=a.client) == p.getNumBodies(physicsClientId=b.client) + 1
