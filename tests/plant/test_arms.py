"""A cell of several arms and cameras: devices, containers, which arm did what, collisions."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from cell_scenarios import one_cube_scenario
from scripted import Servo, approach, pick_and_place, yaw_rotation

from redcube.plant import CellConfig, ConveyorCell, Scenario
from redcube.plant.config import MIN_ARM_SPACING_M, placement_problems
from redcube.plants.base import PlantRequest
from redcube.plants.conveyor import ConveyorCellPlant

DOWN_THE_BELT = {"pose": {"xyz": [-0.25, 0.40, 0.55], "rpy": [np.pi, 0.0, np.pi / 2]}}
TWO = {
    "arms": {
        "E1": {},
        "E2": {
            "base": {"xyz": [0.9, 0.0, 0.0]},
            "container": {"pose": {"xyz": [1.25, -0.15, 0.0]}},
        },
    },
    "cameras": {
        "R1": {},
        "R2": {"pose": {"xyz": [0.65, 0.40, 0.55], "rpy": [np.pi, 0.0, np.pi / 2]}},
    },
    "belt": {"pose": {"xyz": [0.35, 0.40, 0.10]}, "length": 2.0},
}
AWAY = {  # E1 out of the way, E2 where the default arm stands, with the default container
    "arms": {
        "E1": {"base": {"xyz": [-0.6, -0.6, 0.0]}, "container": {"pose": {"xyz": [-0.6, -1.1, 0]}}},
        "E2": {},
    }
}


def test_the_plant_declares_every_arm_and_camera_it_is_given() -> None:
    declared = ConveyorCellPlant.declare_devices(TWO, {})
    assert {n: d.kind for n, d in declared.items()} == {
        "E1": "real_effector",
        "E2": "real_effector",
        "R1": "real_receptor",
        "R2": "real_receptor",
    }
    assert declared["E2"].inputs == declared["E1"].inputs
    small = {**TWO, "cameras": {"R1": {}, "R2": {"width": 320, "height": 240}}}
    assert ConveyorCellPlant.declare_devices(small, {})["R2"].outputs["image"].shape == (
        240,
        320,
        3,
    )
    assert set(ConveyorCellPlant.declare_devices({}, {})) == {"E1", "R1"}  # the default cell


def test_each_camera_is_composited_and_sees_its_part_of_the_belt(make_cell) -> None:
    cell = make_cell(Scenario.model_validate({"duration_s": 0.1}), CellConfig.model_validate(TWO))
    assert list(cell.arms) == ["E1", "E2"] and list(cell.cameras) == ["R1", "R2"]
    for _ in range(50):
        cell.step()
    frames = {}
    for name, camera in cell.cameras.items():
        assert camera.render_mode == "composited"
        frames[name] = cell.read_camera(name)
        assert np.array_equal(frames[name], camera.full_frame())
    # The same layout 0.9 m on (18 slat pitches): each camera sees its arm's part alike.
    assert np.array_equal(frames["R1"], frames["R2"])
    e2 = cell.arms["E2"]
    p.resetJointState(e2.body, e2.joints[0], 2.0, physicsClientId=cell.client)  # into R2's view
    r1, r2 = cell.read_camera("R1"), cell.read_camera("R2")
    assert np.array_equal(r1, frames["R1"]) and not np.array_equal(r2, frames["R2"])
    assert np.array_equal(r2, cell.cameras["R2"].full_frame())
    position, _ = cell.camera_pose("R2")
    assert position == pytest.approx([0.65, 0.40, 0.55])
    summary = cell.summary()
    assert set(summary["cameras"]) == {"R1", "R2"} and set(summary["arms"]) == {"E1", "E2"}


def test_arms_are_read_and_commanded_by_name(make_cell) -> None:
    cell = make_cell(Scenario.model_validate({"duration_s": 0.1}), CellConfig.model_validate(TWO))
    before = {n: cell.read_effector(n)["m_c"].copy() for n in cell.arms}
    turn = np.zeros(6)
    turn[0] = 5.0  # motor rad: 0.05 rad of E2's shoulder
    cell.apply_effector(turn, 0.085, "E2")
    for _ in range(200):
        cell.step()
    after = {n: cell.read_effector(n)["m_c"] for n in cell.arms}
    assert np.allclose(after["E1"], before["E1"], atol=1e-3)
    assert after["E2"][0] - before["E2"][0] == pytest.approx(5.0, abs=0.05)
    tcp1, tcp2 = cell.tcp_pose("E1")[0], cell.tcp_pose("E2")[0]
    assert tcp2[0] - tcp1[0] == pytest.approx(0.9, abs=0.05)  # each arm at its own base


def test_a_cube_at_rest_in_an_arm_s_container_is_binned_by_that_arm(make_cell) -> None:
    cell = make_cell(one_cube_scenario(0.04, speed=0.1), CellConfig.model_validate(TWO))
    cell.step()
    body = cell.scorer.body_of(0)
    p.resetBasePositionAndOrientation(
        body, (1.25, -0.15, 0.1), (0, 0, 0, 1), physicsClientId=cell.client
    )
    p.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0), physicsClientId=cell.client)
    while not cell.cubes[0].final:
        cell.step()
    record = cell.cubes[0]
    assert record.outcome == "binned" and record.binned_by == "E2" and record.grasped_by == []
    summary = cell.summary()
    assert summary["arms"]["E2"]["targets_binned"] == 1
    assert summary["arms"]["E1"]["targets_binned"] == 0
    assert summary["cubes"][0]["binned_by"] == "E2"


def test_the_arm_that_picks_and_bins_a_cube_is_named(make_cell) -> None:
    scenario = one_cube_scenario(0.04, speed=0.05, yaw_deg=[0, 0], lateral_m=[0, 0])
    cell = make_cell(scenario, CellConfig.model_validate(AWAY))
    pick_and_place(cell, 0, device="E2")
    record = cell.cubes[0]
    assert record.outcome == "binned"
    assert (record.grasped_by, record.binned_by, record.shared) == (["E2"], "E2", False)
    summary = cell.summary()
    assert summary["arms"] == {
        "E1": {"targets_binned": 0, "non_targets_binned": 0, "grasps": 0},
        "E2": {"targets_binned": 1, "non_targets_binned": 0, "grasps": 1},
    }
    assert summary["taken_by_two_arms"] == 0 and summary["arm_collisions"]["count"] == 0


def test_a_cube_lifted_by_one_arm_then_the_other_is_taken_by_two_arms(make_cell) -> None:
    scenario = one_cube_scenario(0.04, speed=0.05, yaw_deg=[0, 0], lateral_m=[0, 0])
    facing = {"xyz": [0.3, 0.8, 0.0], "rpy": [0.0, 0.0, np.pi]}  # across the belt from E1
    config = CellConfig.model_validate(
        {"arms": {"E1": {}, "E2": {"base": facing, "container": {"pose": {"xyz": [1.0, 1.2, 0]}}}}}
    )
    cell = make_cell(scenario, config)
    first, second = Servo(cell, device="E1"), Servo(cell, device="E2")
    while not cell.cubes or cell.cube_pose(0)[0][0] < 0.0:
        first.hold(1)
    rot = yaw_rotation(0.0)
    feed = cell.belt.direction * cell.belt_speed
    approach(first, 0, np.zeros(3), rot)
    first.opening = 0.03
    first.hold(400, feed)
    for _ in range(120):  # lift it a little
        first.step_toward(first.tcp().translation + np.array([0, 0, 0.001]), rot, np.zeros(3))
    assert cell.cubes[0].grasped_by == ["E1"] and not cell.cubes[0].shared
    first.opening = 0.085  # let it go onto the belt, and go away
    first.hold(300)
    away = first.tcp().translation + np.array([-0.15, -0.1, 0.15])
    for _ in range(800):
        first.step_toward(away, rot, np.zeros(3))
    assert cell.cubes[0].release_s is not None
    approach(second, 0, np.zeros(3), rot)
    second.opening = 0.03
    second.hold(400, feed)
    for _ in range(120):
        second.step_toward(second.tcp().translation + np.array([0, 0, 0.001]), rot, np.zeros(3))
    record = cell.cubes[0]
    assert record.grasped_by == ["E1", "E2"] and record.shared
    summary = cell.summary()
    assert summary["taken_by_two_arms"] == 1 and summary["arm_collisions"]["count"] == 0
    assert summary["arms"]["E1"]["grasps"] == summary["arms"]["E2"]["grasps"] == 1


def test_arms_driven_into_each_other_are_counted_as_collisions(make_cell) -> None:
    config = CellConfig.model_validate(
        {
            "arms": {
                "E1": {"container": {"pose": {"xyz": [0.0, -0.6, 0.0]}}},
                "E2": {
                    "base": {"xyz": [0.5, 0, 0]},
                    "container": {"pose": {"xyz": [0.5, -0.6, 0]}},
                },
            }
        }
    )
    cell = make_cell(Scenario.model_validate({"duration_s": 0.1}), config)
    turn = np.zeros(6)
    for _ in range(500):  # apart: no contact
        cell.step()
    assert cell.scorer.collisions.count == 0
    turn[0] = -0.2  # motor rad per ms: E1's shoulder swings towards E2
    for _ in range(3000):
        cell.apply_effector(turn, 0.085, "E1")
        cell.step()
    collisions = cell.summary()["arm_collisions"]
    assert collisions["count"] >= 1 and collisions["contact_ms"] >= collisions["count"]
    first = collisions["first"][0]
    assert first["arms"] == ["E1", "E2"] and first["t_s"] > 0.5
    names = {link for pair in first["links"] for link in pair}
    assert names <= {
        p.getJointInfo(cell.arm.body, j, physicsClientId=cell.client)[12].decode()
        for j in range(p.getNumJoints(cell.arm.body, physicsClientId=cell.client))
    } | {"base_link"}


def test_arms_too_close_are_refused_with_the_distance() -> None:
    config = CellConfig.model_validate(
        {
            "arms": {
                "E1": {"container": {"pose": {"xyz": [-0.3, -0.6, 0.0]}}},
                "E2": {
                    "base": {"xyz": [0.3, 0.1, 0]},
                    "container": {"pose": {"xyz": [0.6, -0.6, 0]}},
                },
            }
        }
    )
    ((where, message),) = placement_problems(config)
    assert where == ("arms", "E2", "base")
    assert "0.316 m from arm E1's" in message and f"{MIN_ARM_SPACING_M:.2f} m apart" in message
    with pytest.raises(ValueError, match="at least 0.40 m apart"):
        ConveyorCell(config, Scenario.model_validate({"duration_s": 0.1}))


def test_an_arm_beside_another_arm_s_container_is_refused() -> None:
    config = CellConfig.model_validate(
        {
            "arms": {
                "E1": {},
                "E2": {
                    "base": {"xyz": [0.6, 0.0, 0.0]},
                    "container": {"pose": {"xyz": [0.95, -0.6, 0]}},
                },
            }
        }
    )
    ((where, message),) = placement_problems(config)
    assert where == ("arms", "E2", "base")
    assert message.startswith("arm E2's base stands 0.090 m from arm E1's container")
    assert not placement_problems(CellConfig())  # the default cell stands as it always has


def test_the_conveyor_plant_senses_and_drives_each_device_by_name() -> None:
    request = PlantRequest(params=TWO, scenario=None)
    plant = ConveyorCellPlant(request)
    try:
        plant.actuate("E2", {"m_dp": [5.0, 0, 0, 0, 0, 0], "w_e": 0.085})
        plant.advance(200)
        e1, e2 = plant.sense("E1"), plant.sense("E2")
        assert e2["m_c"][0] - e1["m_c"][0] == pytest.approx(5.0, abs=0.05)
        assert plant.sense("R2")["image"].shape == (480, 640, 3)
        bodies = plant.bodies()
        assert {"tcp/E1", "tcp/E2", "container/E1", "container/E2"} <= set(bodies)
    finally:
        plant.close()
