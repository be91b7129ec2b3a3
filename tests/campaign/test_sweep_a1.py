"""The reference agent's campaign as the issue states it, shortened for CI: four seeds of
the short scenario on two workers, six simulated seconds each; then again, which does
nothing. (The full-length figures are benchmarks/a1_seeds.py's and benchmarks/sweep.py's.)"""

from __future__ import annotations

import csv
import json

from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

A1 = str(SPECS / "agent_a1.yaml")
SHORT = str(SPECS / "scenarios" / "short.yaml")


def test_four_seeds_of_the_short_scenario_then_nothing_to_do(tmp_path):
    out = tmp_path / "a1"
    argv = ["sweep", A1, "--scenario", SHORT, "--seeds", "1-4", "--jobs", "2", "--duration", "6",
            "--out", str(out)]  # fmt: skip
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 0, result.output
    assert "4 to run on 2 local worker processes" in result.output
    assert "## Red cubes binned" in result.output
    found = sorted((out / "jobs" / "short" / "base").glob("seed-*.json"))
    assert [p.name for p in found] == [f"seed-{n}.json" for n in (1, 2, 3, 4)]
    reports = [json.loads(p.read_text()) for p in found]
    assert [r["seed"] for r in reports] == [1, 2, 3, 4]
    assert all(r["sim_time_s"] == 6.0 and r["job"]["status"] == "ok" for r in reports)
    assert all(c["belt_speed_mps"] > 0 for r in reports for c in r["plant"]["cubes"])
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["seed"]) for r in rows] == [1, 2, 3, 4]
    for column in (
        "targets_spawned",
        "targets_binned",
        "targets_missed",
        "targets_dropped",
        "non_targets_binned",
        "median_grasp_error_mm",
        "p99_ms.c1",
        "p99_ms.e1_1",
        "p99_ms.r1_1",
        "real_time_factor",
    ):
        assert column in rows[0], column
    cubes = sum(int(r["targets_spawned"]) + int(r["non_targets_spawned"]) for r in rows)
    assert cubes >= 4  # one at the start of every run
    md = (out / "summary.md").read_text()
    assert "| short | `base` | 4/4 | 0 |" in md and "95 % CI" in md
    plots = {p.name for p in (out / "plots").iterdir()}
    for name in ("binned_rate", "outcome_vs_belt_speed", "compute_p99"):
        assert {f"{name}.png", f"{name}.svg"} <= plots, plots
    if any(c["grasp_error_mm"] is not None for r in reports for c in r["plant"]["cubes"]):
        assert "grasp_error.png" in plots
    before = {p: p.stat().st_mtime_ns for p in (out / "jobs").rglob("*.json")}
    again = CliRunner().invoke(app, argv)
    assert again.exit_code == 0, again.output
    assert "4 already done" in again.output and "nothing to do" in again.output
    assert {p: p.stat().st_mtime_ns for p in before} == before
