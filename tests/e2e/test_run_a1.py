"""End to end, as a user calls it: `redcube run specs/agent_a1.yaml` against the cell."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

REPORT_KEYS = {"sim_time_s", "wall_time_s", "real_time_factor", "subsystems", "plant"}
PLANT_KEYS = {
    "model",
    "seed",
    "targets_spawned",
    "targets_binned",
    "targets_missed",
    "targets_dropped",
    "non_targets_spawned",
    "non_targets_binned",
    "cubes",
}
CUBE_KEYS = {
    "id",
    "color",
    "target",
    "size_m",
    "outcome",
    "t_spawn_s",
    "t_grasp_s",
    "t_release_s",
    "grasp_error_mm",
}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("run")
    report, trace = tmp / "report.json", tmp / "trace.jsonl"
    result = CliRunner().invoke(
        app,
        [
            "run",
            str(SPECS / "agent_a1.yaml"),
            "--scenario",
            str(SPECS / "scenarios" / "short.yaml"),
            "--report",
            str(report),
            "--trace",
            str(trace),
        ],
    )
    return result, json.loads(report.read_text()), trace


def test_short_scenario_bins_the_red_cubes_and_only_them(short_run):
    result, report, _ = short_run
    assert result.exit_code == 0, result.output
    assert REPORT_KEYS <= set(report)
    assert report["outcome"] == "finished"
    cell = report["plant"]
    assert PLANT_KEYS <= set(cell) and cell["model"] == "conveyor_cell"
    assert cell["targets_spawned"] >= 1
    assert cell["targets_binned"] == cell["targets_spawned"]
    assert cell["non_targets_spawned"] >= 1 and cell["non_targets_binned"] == 0
    for cube in cell["cubes"]:
        assert CUBE_KEYS <= set(cube)
        if cube["target"]:
            assert cube["outcome"] == "binned"
            assert cube["grasp_error_mm"] is not None and cube["grasp_error_mm"] <= 5.0
            assert cube["t_spawn_s"] < cube["t_grasp_s"] < cube["t_release_s"]
        else:
            assert cube["outcome"] == "missed"


def test_report_has_timing_of_every_subsystem(short_run):
    _, report, _ = short_run
    assert set(report["subsystems"]) == {"c1", "e1_1", "r1_1"}
    for name, period in (("c1", 10), ("e1_1", 1), ("r1_1", 40)):
        timing = report["subsystems"][name]
        assert timing["period_ms"] == period
        assert timing["steps"] == pytest.approx(report["sim_time_s"] * 1000 / period, abs=1)
        assert set(timing["compute_ms"]) == {"p50", "p99", "max"}


def test_trace_summary_reads_the_run(short_run):
    _, _, trace = short_run
    result = CliRunner().invoke(app, ["trace", "summary", str(trace)])
    assert result.exit_code == 0
    assert "Pick" in result.output and "Place" in result.output and "Move" in result.output


def test_same_seed_same_trace(tmp_path):
    traces = []
    for name in ("a", "b"):
        trace = tmp_path / f"{name}.jsonl"
        result = CliRunner().invoke(
            app,
            [
                "run",
                str(SPECS / "agent_a1.yaml"),
                "--seed",
                "3",
                "--duration",
                "1.5",
                "--trace",
                str(trace),
                "--quiet",
            ],
        )
        assert result.exit_code == 0, result.output
        lines = [json.loads(x) for x in trace.read_text().splitlines()]
        traces.append([{k: v for k, v in r.items() if k not in ("compute_us",)} for r in lines])
    assert traces[0] == traces[1]
    images = [r for r in traces[0] if r.get("sub") == "r1_1"]
    assert images, "the receptor ran"


def test_video_has_one_frame_per_camera_frame(tmp_path):
    import imageio.v2 as imageio

    video = tmp_path / "run.mp4"
    result = CliRunner().invoke(
        app,
        ["run", str(SPECS / "agent_a1.yaml"), "--duration", "1", "--video", str(video), "--quiet"],
    )
    assert result.exit_code == 0, result.output
    reader = imageio.get_reader(str(video))
    frames = sum(1 for _ in reader)
    assert frames == 25
    width, height = reader.get_meta_data()["size"]  # status bar over camera | side view
    assert height == 56 + 360 and width % 16 == 0 and 480 + 200 < width < 480 + 480
