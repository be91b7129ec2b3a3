"""The faults of the world: each kind injected at a given time shows its effect; the counts
are in the summary; faults are drawn from the seed and change nothing else."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from cell_scenarios import RED, one_cube_scenario
from scripted import pick_and_place

from redcube.plant import Scenario
from redcube.plant.faults import draw_events

TIMED = {
    "camera_blackout": {"at": [1.0], "duration_s": 0.5},
    "frame_freeze": {"at": [2.0], "duration_s": 0.5},
    "belt_stop": {"at": [3.0], "duration_s": 1.0},
    "belt_jerk": {"at": [4.5], "duration_s": 0.5, "speed_change_mps": 0.04},
    "cube_knock": {"at": [5.2], "distance_m": 0.03},
}

CLOSE = {"colors": [RED], "spacing_m": [0.1, 0.15], "size_m": [0.03, 0.04]}


def _scenario(faults: dict[str, Any], **extra: Any) -> Scenario:
    return Scenario.model_validate(
        {
            "duration_s": 10,
            "belt": {"speed_mps": {"profile": "constant", "value": 0.08}},
            "cubes": {"colors": [RED], "lateral_m": [0.0, 0.0]},
            "faults": faults,
            **extra,
        }
    )


def test_each_timed_fault_shows_its_effect(make_cell) -> None:
    cell = make_cell(_scenario(TIMED))
    frames: dict[float, np.ndarray | None] = {}
    speeds: dict[float, float] = {}
    across: dict[float, float] = {}
    while cell.time_s < 6.0:
        cell.step()
        if cell.tick % 40 == 0:
            frames[round(cell.time_s, 3)] = cell.read_camera()
        if cell.tick % 100 == 0:
            speeds[round(cell.time_s, 3)] = cell.belt_speed
            across[round(cell.time_s, 3)] = cell.belt.across(cell.cube_pose(0)[0])
    lit = frames[0.96]
    assert lit is not None and lit.max() > 100
    for t in (1.0, 1.2, 1.44):  # blackout: black frames of the camera's shape
        image = frames[t]
        assert image is not None and image.shape == lit.shape and not image.any()
    assert frames[1.52] is not None and frames[1.52].max() > 100
    before = frames[1.96]
    for t in (2.0, 2.2, 2.48):  # freeze: the frame before it, again, byte for byte
        assert np.array_equal(frames[t], before)
    assert not np.array_equal(frames[2.52], before)
    assert speeds[2.9] == pytest.approx(0.08)
    assert speeds[3.0] == speeds[3.5] == speeds[3.9] == 0.0  # the stop
    assert speeds[4.0] == pytest.approx(0.08)
    assert speeds[4.5] == speeds[4.9] == pytest.approx(0.12)  # the jerk
    assert speeds[5.0] == pytest.approx(0.08)
    pushed = across[5.9] - across[5.1]  # the knock: sideways, by about its distance
    assert abs(pushed) == pytest.approx(0.03, rel=0.25)
    faults = cell.summary()["faults"]
    assert {k: v["injected"] for k, v in faults.items()} == {k: 1 for k in TIMED}
    assert faults["camera_blackout"]["events"] == [{"t_s": 1.0, "duration_s": 0.5}]
    assert faults["belt_jerk"]["events"][0]["speed_change_mps"] == 0.04
    knock = faults["cube_knock"]["events"][0]
    assert knock["cube"] == 0 and knock["t_s"] == 5.2 and knock["distance_m"] == 0.03
    assert faults["cube_knock"]["waiting"] == 0


def test_a_knock_never_pushes_a_cube_off_the_belt(make_cell) -> None:
    scenario = _scenario(
        {"cube_knock": {"at": [1.0, 2.0, 3.0], "distance_m": 0.2}},
        cubes={"colors": [RED], "lateral_m": [0.05, 0.05], "sizes_m": [0.06]},
    )
    cell = make_cell(scenario)
    while cell.time_s < 4.5:
        cell.step()
    position = cell.cube_pose(0)[0]
    assert cell.belt.over(position) and abs(cell.belt.across(position)) < 0.12 - 0.03
    assert cell.summary()["faults"]["cube_knock"]["injected"] == 3


def test_a_slip_drops_the_carried_cube_back_on_the_belt(make_cell) -> None:
    scenario = one_cube_scenario(0.045, yaw_deg=[0, 0], lateral_m=[0, 0])
    scenario = scenario.model_copy(
        update={"faults": Scenario.model_validate(
            {"faults": {"gripper_slip": {"at": [0.0], "after_s": 0.05}}}
        ).faults}
    )
    cell = make_cell(scenario)
    pick_and_place(cell, 0)
    record = cell.cubes[0]
    slip = cell.summary()["faults"]["gripper_slip"]
    assert slip["injected"] == 1 and slip["waiting"] == 0
    (event,) = slip["events"]
    assert event["cube"] == 0 and event["held_s"] == pytest.approx(0.05, abs=0.002)
    assert record.grasp_s is not None
    assert event["t_s"] == pytest.approx(record.grasp_s + 0.05, abs=0.003)
    # It fell out of the hand: the fingers closed on nothing and it is not binned
    assert record.outcome != "binned"
    assert record.release_s is not None and record.release_s <= event["t_s"] + 0.002
    # ... and it lies on the belt again, live, its collisions with the arm on again
    assert not record.final or record.outcome == "missed"
    assert not cell.faults._slipping


def test_counts_and_determinism_with_random_faults(make_cell) -> None:
    rates = {
        "camera_blackout": {"rate_per_min": 6, "duration_s": [0.2, 0.5]},
        "frame_freeze": {"rate_per_min": 6, "duration_s": [0.2, 0.5]},
        "belt_stop": {"rate_per_min": 6, "duration_s": [0.2, 0.5]},
        "belt_jerk": {"rate_per_min": 6, "duration_s": [0.2, 0.5]},
        "cube_knock": {"rate_per_min": 12},
    }
    runs = []
    for _ in range(2):
        cell = make_cell(_scenario(rates, duration_s=8, cubes=CLOSE), seed=5)
        while cell.time_s < 8.0:
            cell.step()
        runs.append(cell.summary())
    assert runs[0]["faults"] == runs[1]["faults"]
    assert runs[0]["cubes"] == runs[1]["cubes"]
    counts = {k: v["injected"] for k, v in runs[0]["faults"].items()}
    assert sum(counts.values()) > 5 and all(
        v["injected"] == len(v["events"]) for v in runs[0]["faults"].values()
    )
    # the same run without faults draws the same cubes (times differ: the belt stopped)
    cell = make_cell(_scenario({}, duration_s=8, cubes=CLOSE), seed=5)
    while cell.time_s < 8.0:
        cell.step()
    plain = cell.summary()["cubes"]
    keys = ("color", "size_m", "yaw_deg", "lateral_m")
    faulted = runs[0]["cubes"]
    n = min(len(plain), len(faulted))
    assert n >= 2
    assert [[c[k] for k in keys] for c in plain[:n]] == [[c[k] for k in keys] for c in faulted[:n]]


def test_fault_streams_are_independent_of_each_other() -> None:
    one = Scenario.model_validate({"faults": {"belt_stop": {"rate_per_min": 2}}})
    two = Scenario.model_validate(
        {"faults": {"belt_stop": {"rate_per_min": 2}, "camera_blackout": {"rate_per_min": 3}}}
    )
    stops = [
        [(e.due_s, e.duration_s) for e in draw_events(s.faults, np.random.default_rng(7), 60)
         if e.kind == "belt_stop"]
        for s in (one, two)
    ]
    assert stops[0] == stops[1] and len(stops[0]) >= 1


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("faults:\n  belt_stop: {rate_per_min: .inf}\n", "2:29", "finite number"),
        ("faults:\n  belt_stop: {rate_per_min: 61}\n", "2:29", "at most 60"),
        ("faults:\n  belt_jerk: {at: [1], speed_change_mps: true}\n", "2:42", "or a range"),
        ("faults:\n  cube_knock:\n    at: [1, -2]\n", "3:9", "-2.0 is outside"),
        ("faults:\n  frame_freeze: {at: [1], duration_s: 0}\n", "2:39", "0.0 is outside"),
        ("faults:\n  gripper_slip: {}\n", "2:17", "give either 'at'"),
        ("duration_s: 5\nfaults:\n  camera_blackout: {at: [6]}\n", "3:26", "after the spawn"),
        ("faults:\n  belt_stop: {rate_per_min: 10, duration_s: 4}\n", "2:29", "faulted 67%"),
        ("faults:\n  knock: {rate_per_min: 1}\n", "2:3", "unknown key 'knock'"),
    ],
)
def test_a_bad_faults_section_is_located(tmp_path, text: str, where: str, message: str) -> None:
    from redcube.errors import SpecError
    from redcube.plant import load_scenario

    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_scenario(path)
    (diag,) = info.value.diagnostics
    assert str(diag.location) == f"{path}:{where}", diag.render(with_excerpt=False)
    assert message in diag.message, diag.message


def test_a_cell_refuses_faults_that_cannot_be() -> None:
    from redcube.plant import ConveyorCell

    scenario = Scenario.model_validate({"duration_s": 5, "faults": {"belt_stop": {"at": [9]}}})
    with pytest.raises(ValueError, match="after the spawn window"):
        ConveyorCell(scenario=scenario)
