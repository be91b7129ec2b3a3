"""The Ray backend on a local Ray instance of 2 CPUs: the same jobs give the same results
as on the local processes, and a failing job is recorded the same way.

Ray is an optional extra (`pip install -e ".[ray]"`, which .ci/run installs); without it
these tests are skipped on a developer's machine and fail in CI, where it must be there.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

if not os.environ.get("CI"):
    pytest.importorskip("ray")

TRAFFIC = SPECS / "examples" / "traffic_light.yaml"
THERMOSTAT = SPECS / "examples" / "thermostat.yaml"
FAULTY = Path(__file__).resolve().parent / "faulty" / "faulty.yaml"
TIMING = {"wall_time_s", "real_time_factor", "message"}
"""Columns that measure the machine, not the run."""


def sweep(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["sweep", *args])
    assert "Traceback" not in result.output, result.output
    return result.exit_code, result.output


def reports(folder: Path) -> dict[str, dict]:
    return {
        str(p.relative_to(folder)): json.loads(p.read_text())
        for p in sorted((folder / "jobs").rglob("*.json"))
    }


def table(folder: Path) -> list[dict[str, str]]:
    with open(folder / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return [
        {k: v for k, v in r.items() if k not in TIMING and not k.startswith("p99_ms.")}
        for r in rows
    ]


def test_ray_gives_the_summary_of_the_local_backend(tmp_path):
    common = ["--seeds", "1-3", "--grid", "controller.memory.green_min=30,50", "--jobs", "2"]
    code, text = sweep(str(TRAFFIC), *common, "--out", str(tmp_path / "local"))
    assert code == 0, text
    code, text = sweep(
        str(TRAFFIC), *common, "--backend", "ray", "--out", str(tmp_path / "ray"), "--no-plots"
    )
    assert code == 0, text
    assert "6 to run on Ray tasks on a local Ray instance, 2 at once" in text
    local, ray = table(tmp_path / "local"), table(tmp_path / "ray")
    assert len(ray) == 6 and ray == local
    assert {r["plant.commands.L1"] for r in ray} == {"1200"}
    for key, report in reports(tmp_path / "ray").items():
        alone = reports(tmp_path / "local")[key]
        for part in ("seed", "outcome", "sim_time_s", "behaviours", "final_memory", "plant"):
            assert report[part] == alone[part], (key, part)
    md_local = (tmp_path / "local" / "summary.md").read_text()
    md_ray = (tmp_path / "ray" / "summary.md").read_text()

    def tables(md: str) -> str:  # the variants and the plant's figures, not the timings
        return md.split("\n## ", 1)[1].split("## Compute")[0]

    assert tables(md_ray) == tables(md_local) and "green_min=30" in tables(md_ray)


def test_ray_records_failures_crashes_and_timeouts_as_failed_jobs(tmp_path):
    code, text = sweep(
        str(FAULTY), "--grid", "c.Act.act.mode=ok,raise,exit,sleep", "--duration", "1",
        "--job-timeout", "90", "--backend", "ray", "--jobs", "2", "--out", str(tmp_path / "c"),
        "--no-plots",
    )  # fmt: skip
    # 90 s: a Ray worker's start on a machine whose cores other work shares took over 20 s
    assert code == 3, text
    outcomes = {r["variant"]: r["outcome"] for r in table(tmp_path / "c")}
    assert outcomes == {
        "mode=ok": "duration",
        "mode=raise": "error",
        "mode=exit": "crash",
        "mode=sleep": "timeout",
    }


def test_an_unreachable_cluster_is_one_message(tmp_path):
    code, text = sweep(
        str(THERMOSTAT), "--backend", "ray", "--address", "127.0.0.1:1", "--out", str(tmp_path)
    )
    assert code == 1 and "cannot start or reach the Ray cluster at 127.0.0.1:1" in text
