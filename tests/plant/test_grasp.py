"""The gripper holds every cube size through a 1 m/s transport and bins it."""

from __future__ import annotations

import numpy as np
import pytest
from cell_scenarios import one_cube_scenario
from scripted import Servo, approach, pick_and_place


@pytest.mark.parametrize("size", [0.03, 0.045, 0.06])
def test_pick_transport_at_1_mps_and_bin(make_cell, size: float) -> None:
    cell = make_cell(one_cube_scenario(size, yaw_deg=[20, 20], lateral_m=[0.03, 0.03]))
    figures = pick_and_place(cell, 0)
    record = cell.cubes[0]
    assert record.outcome == "binned" and record.final
    assert figures["peak_speed"] == pytest.approx(1.0, abs=0.05)  # really moved at 1 m/s
    assert figures["slip_m"] < 0.003  # the cube did not move in the hand
    assert figures["held_opening_m"] > size - 0.0005  # no crushing or penetration
    assert record.grasp_s is not None and record.release_s is not None
    assert record.release_s > record.grasp_s
    assert record.grasp_error_mm is not None and record.grasp_error_mm < 2.0
    assert len(cell.cubes) == 1
    position, _ = cell.cube_pose(0)  # binned cubes stay in the simulation
    assert abs(position[0] - 0.35) < 0.15 and abs(position[1] + 0.15) < 0.15


def test_coupled_fingers_centre_an_offset_cube(make_cell) -> None:
    """Close on a cube 8 mm off the grasp centre: the gear coupling centres it."""
    cell = make_cell(one_cube_scenario(0.045, speed=0.05, yaw_deg=[0, 0], lateral_m=[0, 0]))
    servo = Servo(cell)
    while len(cell.cubes) == 0 or cell.cube_pose(0)[0][0] < -0.40:
        servo.hold(1)
    feed = cell.belt.direction * cell.belt_speed
    rot = np.diag([1.0, -1.0, -1.0])
    approach(servo, 0, np.array([0.008, 0.0, 0.0]), rot)
    tcp_pos, tcp_rot = cell.tcp_pose()
    assert (tcp_rot.T @ (cell.cube_pose(0)[0] - tcp_pos))[0] == pytest.approx(-0.008, abs=3e-4)
    servo.opening = 0.035
    for _ in range(500):
        servo.step_toward(servo.tcp().translation, rot, feed)
    tcp_pos, tcp_rot = cell.tcp_pose()
    offset = tcp_rot.T @ (cell.cube_pose(0)[0] - tcp_pos)
    assert abs(offset[0]) < 0.0015
    w_c = cell.read_effector()["w_c"]
    assert w_c == pytest.approx(0.045, abs=0.0005)
