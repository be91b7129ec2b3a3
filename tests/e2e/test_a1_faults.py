"""The reference agent through the CLI on the short scenario with one fault of each kind.

The first red cube slips out of the gripper 80 or 120 ms after it was lifted (it flies on
upwards and falls back on the belt past the gripper), then the camera blacks out, freezes,
the belt stops, jerks, and a cube is knocked sideways. The run must end as a finished run,
with every fault counted in the report and printed, the slipped cube picked again and
binned, and no other cube binned. The 80 ms case lost the cube before `settle_first` (a
Pick waits for a track of 4 measurements: c1 no longer goes back for a cube seen while it
falls; docs/reference-agent.md, "Faults of the world").
"""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

FAULTS = """
faults:
  gripper_slip: {at: [0], after_s: AFTER_S}
  camera_blackout: {at: [4.0], duration_s: 1.0}
  frame_freeze: {at: [6.0], duration_s: 0.6}
  belt_stop: {at: [8.0], duration_s: 1.5}
  belt_jerk: {at: [10.0], duration_s: 0.4, speed_change_mps: -0.03}
  cube_knock: {at: [11.0], distance_m: 0.02}
"""


@pytest.fixture(scope="module", params=["0.08", "0.12"], ids=["slip_at_80ms", "slip_at_120ms"])
def faulted_run(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("faults")
    scenario = tmp / "short_faults.yaml"
    short = (SPECS / "scenarios" / "short.yaml").read_text(encoding="utf-8")
    scenario.write_text(short + FAULTS.replace("AFTER_S", request.param), encoding="utf-8")
    report = tmp / "report.json"
    result = CliRunner().invoke(
        app,
        [
            "run",
            str(SPECS / "agent_a1.yaml"),
            "--scenario",
            str(scenario),
            "--report",
            str(report),
        ],
    )
    return result, json.loads(report.read_text(encoding="utf-8"))


def test_the_run_finishes_with_every_fault_counted(faulted_run):
    result, report = faulted_run
    assert result.exit_code == 0, result.output
    assert report["outcome"] == "finished"
    faults = report["plant"]["faults"]
    assert {kind: entry["injected"] for kind, entry in faults.items()} == {
        "camera_blackout": 1,
        "frame_freeze": 1,
        "gripper_slip": 1,
        "belt_stop": 1,
        "belt_jerk": 1,
        "cube_knock": 1,
    }
    assert "faults injected: camera_blackout 1 (at 4.0 s); frame_freeze 1 (at 6.0 s)" in (
        result.output
    )


def test_the_slipped_cube_is_picked_again_and_only_red_cubes_are_binned(faulted_run):
    _, report = faulted_run
    cell = report["plant"]
    (slip,) = cell["faults"]["gripper_slip"]["events"]
    cubes = {c["id"]: c for c in cell["cubes"]}
    slipped = cubes[slip["cube"]]
    assert slipped["target"] and slipped["outcome"] == "binned"
    assert slipped["t_grasp_s"] < slip["t_s"] < slipped["t_release_s"]  # taken again later
    assert cell["targets_binned"] == cell["targets_spawned"] >= 2
    assert cell["non_targets_binned"] == 0
