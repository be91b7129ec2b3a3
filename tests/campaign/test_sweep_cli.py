"""`redcube sweep` as a designer uses it, on the fast examples: grids over a block parameter
and a period, resuming, failures of every kind recorded without stopping the campaign,
Ctrl-C, bad input, and the summary."""

from __future__ import annotations

import csv
import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import ROOT, SPECS

THERMOSTAT = SPECS / "examples" / "thermostat.yaml"
HERE = Path(__file__).resolve().parent
FAULTY = HERE / "faulty" / "faulty.yaml"
ALPHA = "thermo.Smooth.smooth.alpha"


def sweep(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["sweep", *args])
    assert "Traceback" not in result.output, result.output
    return result.exit_code, result.output


def reports(folder: Path) -> dict[str, dict]:
    return {
        str(p.relative_to(folder / "jobs").with_suffix("")): json.loads(p.read_text())
        for p in sorted((folder / "jobs").rglob("*.json"))
    }


@pytest.fixture(scope="module")
def grid(tmp_path_factory) -> tuple[Path, str]:
    """Two seeds × a block parameter at two values × c's period at two values."""
    out = tmp_path_factory.mktemp("grid") / "campaign"
    code, text = sweep(
        str(THERMOSTAT),
        "--seeds", "1-2",
        "--grid", f"{ALPHA}=0.3,0.8",
        "--grid", "c.period_ms=1000,2000",
        "--duration", "900",
        "--jobs", "2",
        "--out", str(out),
    )  # fmt: skip
    assert code == 0, text
    return out, text


def test_each_report_carries_its_overrides_and_its_variant_runs(grid):
    out, text = grid
    found = reports(out)
    assert len(found) == 8
    for key, r in found.items():
        job = r["job"]
        alpha, period = job["overrides"][ALPHA], job["overrides"]["c.period_ms"]
        assert key == f"none/alpha={alpha},period_ms={period}/seed-{job['seed']}"
        assert job["status"] == "ok" and r["outcome"] == "duration" and r["sim_time_s"] == 900
        assert r["subsystems"]["c"]["period_ms"] == period
        assert r["subsystems"]["c"]["steps"] == 900_000 // period
    same_seed = [
        r
        for r in found.values()
        if r["job"]["seed"] == 1 and r["job"]["overrides"]["c.period_ms"] == 2000
    ]
    smoothed = {r["job"]["overrides"][ALPHA]: r["final_memory"]["thermo"]["t_f"] for r in same_seed}
    assert smoothed[0.3] != smoothed[0.8]  # the parameter reached the block
    assert "8 jobs run" in text and "0 failed" in text


def test_the_derived_figures_change_with_the_period(grid):
    out, _ = grid
    for r in reports(out).values():
        ratio = r["job"]["overrides"]["c.period_ms"] // 1000
        assert f"c step / thermo step = {ratio}" in r["job"]["facts"]
        assert f"0.{28 * ratio:03d} degC per c step ({1000 * ratio} ms)" in " ".join(
            r["job"]["facts"]
        )
    described = (out / "variants" / "alpha=0.3,period_ms=2000.md").read_text()
    assert "2000" in described and "0.3" in described
    info = json.loads((out / "variants" / "alpha=0.8,period_ms=1000.json").read_text())
    assert info["overrides"] == {ALPHA: 0.8, "c.period_ms": 1000}
    assert "c step / heater step = 1" in info["facts"]


def test_the_csv_has_a_row_per_job_and_a_column_per_override(grid):
    out, _ = grid
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8
    assert {r[ALPHA] for r in rows} == {"0.3", "0.8"} and {r["c.period_ms"] for r in rows} == {
        "1000",
        "2000",
    }
    for column in (
        "key",
        "seed",
        "outcome",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "p99_ms.c",
        "plant.heater_energy_kwh",
        "plant.time_in_band_s",
    ):
        assert all(r[column] != "" for r in rows), column
    assert "targets_binned" not in rows[0]  # no cubes in a room


def test_the_summary_and_the_plots(grid):
    out, _ = grid
    md = (out / "summary.md").read_text()
    assert "## Plant figures" in md and "heater_energy_kwh" in md and "## Variants" in md
    assert "`alpha=0.3,period_ms=2000`" in md and "## Failures" not in md
    for name in ("plant_figures", "compute_p99"):
        assert (out / "plots" / f"{name}.png").stat().st_size > 10_000
        assert "<svg" in (out / "plots" / f"{name}.svg").read_text()
    code, text = sweep("summary", str(out))
    assert code == 0 and text.strip() == md.strip()


def test_running_again_does_nothing_and_says_so(grid):
    out, _ = grid
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file() and p.name != ".lock"}
    code, text = sweep(
        str(THERMOSTAT), "--seeds", "1-2", "--grid", f"{ALPHA}=0.3,0.8",
        "--grid", "c.period_ms=1000,2000", "--duration", "900", "--out", str(out),
    )  # fmt: skip
    assert code == 0, text
    assert "8 already done" in text and "nothing to do" in text
    after = {p: p.stat().st_mtime_ns for p in before}
    changed = [p for p in before if before[p] != after[p] and p.name != "campaign.json"]
    assert changed == []


def test_more_seeds_run_only_the_new_jobs_and_a_changed_spec_reruns(tmp_path):
    shutil.copytree(SPECS / "examples", tmp_path / "ex")
    spec, out = tmp_path / "ex" / "thermostat.yaml", tmp_path / "c"
    args = ["--duration", "300", "--out", str(out)]
    assert sweep(str(spec), "--seeds", "1-2", *args)[0] == 0
    code, text = sweep(str(spec), "--seeds", "1-3", *args)
    assert code == 0 and "2 already done" in text and "1 to run" in text
    spec.write_text(spec.read_text().replace("noise_degc: 0.05", "noise_degc: 0.1"))
    code, text = sweep(str(spec), "--seeds", "1-3", *args)
    assert code == 0 and "3 reports made with another spec" in text and "3 to run" in text
    assert all(r["plant"]["params"]["noise_degc"] == 0.1 for r in reports(out).values())
    (tmp_path / "ex" / "thermostat_blocks.py").write_text(
        (tmp_path / "ex" / "thermostat_blocks.py").read_text() + "\n# edited\n"
    )
    code, text = sweep(str(spec), "--seeds", "1-3", *args)
    assert "3 to run" in text  # the code beside the spec is part of a job


def test_a_job_that_fails_in_any_way_is_recorded_and_the_campaign_goes_on(tmp_path):
    out = tmp_path / "c"
    code, text = sweep(
        str(FAULTY), "--grid", "c.Act.act.mode=ok,raise,exit,sleep", "--duration", "1",
        "--job-timeout", "8", "--jobs", "2", "--out", str(out),
    )  # fmt: skip
    assert code == 3, text
    found = {r["job"]["coordinates"]["c.Act.act.mode"]: r for r in reports(out).values()}
    assert set(found) == {"ok", "raise", "exit", "sleep"}
    assert found["ok"]["job"]["status"] == "ok" and found["ok"]["final_memory"]["c"]["n"] == 10
    raised = found["raise"]["job"]
    assert (raised["status"], raised["failure"]) == ("failed", "error")
    assert (
        "asked to fail at the fourth step" in raised["message"]
        and "faulty_blocks.py" in raised["message"]
    )
    crashed = found["exit"]["job"]
    assert crashed["failure"] == "crash" and "exit code 3" in crashed["message"]
    timed = found["sleep"]["job"]
    assert timed["failure"] == "timeout" and "--job-timeout 8 s" in timed["message"]
    md = (out / "summary.md").read_text()
    assert "## Failures" in md
    for cause in ("| error |", "| crash |", "| timeout |"):
        assert cause in md
    with open(out / "summary.csv", newline="") as f:
        outcomes = {r["variant"]: r["outcome"] for r in csv.DictReader(f)}
    assert outcomes == {
        "mode=ok": "duration",
        "mode=raise": "error",
        "mode=exit": "crash",
        "mode=sleep": "timeout",
    }
    code, text = sweep(
        str(FAULTY), "--grid", "c.Act.act.mode=ok,raise,exit,sleep", "--duration", "1",
        "--out", str(out),
    )  # fmt: skip
    assert code == 3 and "nothing to do" in text and "(3 failed)" in text


def test_a_sweep_job_is_the_run_of_the_same_seed(tmp_path):
    out, report = tmp_path / "c", tmp_path / "run.json"
    assert sweep(str(THERMOSTAT), "--seeds", "3", "--duration", "600", "--out", str(out))[0] == 0
    result = CliRunner().invoke(
        app, ["run", str(THERMOSTAT), "--seed", "3", "--duration", "600", "--report", str(report),
              "--quiet"]
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    (job,) = reports(out).values()
    alone = json.loads(report.read_text())
    for key in ("seed", "outcome", "sim_time_s", "behaviours", "final_memory", "plant"):
        assert job[key] == alone[key], key


def test_progress_lines_without_a_terminal_and_a_dry_run(tmp_path):
    out = tmp_path / "c"
    code, text = sweep(str(THERMOSTAT), "--grid", "c.period_ms=1000,2000", "--dry-run",
                       "--out", str(out))  # fmt: skip
    assert code == 0 and "dry run: nothing run" in text and "c step / thermo step = 2" in text
    assert (out / "campaign.json").is_file() and not (out / "jobs").exists()
    assert (out / "variants" / "period_ms=2000.md").is_file()
    code, text = sweep(str(THERMOSTAT), "--grid", "c.period_ms=1000,2000", "--duration", "60",
                       "--out", str(out))  # fmt: skip
    assert code == 0, text
    assert "2 to run on 2 local worker processes" in text and "sweep: 2/2 jobs done" in text


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--set", "c.peroid_ms=3"], "subsystem c has no key or behaviour 'peroid_ms'"),
        (["--set", "c.period_ms=0"], "--set c.period_ms=0"),
        (["--seeds", "9-1"], "runs backwards"),
        (["--scenario", "nope.yaml"], "nope.yaml: error: scenario file not found"),
        (["--backend", "local", "--address", "auto"], "--address names a Ray cluster"),
        (["--job-timeout", "0"], "--job-timeout must be > 0"),
    ],
)
def test_bad_input_is_one_located_message_and_exit_1(tmp_path, args, says):
    code, text = sweep(str(THERMOSTAT), *args, "--out", str(tmp_path / "c"))
    assert code == 1 and says in text, text
    assert not (tmp_path / "c" / "jobs").exists()


def test_an_out_folder_that_cannot_be_made_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    for out in (blocker, blocker / "sub"):
        code, text = sweep(str(THERMOSTAT), "--out", str(out))
        assert code == 1 and f"--out {out}" in text, text


def test_the_summary_of_a_folder_that_is_not_a_campaign(tmp_path):
    code, text = sweep("summary", str(tmp_path))
    assert code == 1 and "not a campaign folder" in text


def test_ray_missing_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    code, text = sweep(str(THERMOSTAT), "--backend", "ray", "--out", str(tmp_path / "c"))
    assert code == 1 and "pip install 'redcube[ray]'" in text


def test_ctrl_c_keeps_every_finished_report_and_the_same_command_goes_on(tmp_path):
    out = tmp_path / "c"
    mode = "c.Act.act.mode=slow"
    cmd = [sys.executable, "-m", "redcube.cli", "sweep", str(FAULTY), "--set", mode,
           "--seeds", "1-12", "--duration", "1", "--jobs", "2", "--out", str(out)]  # fmt: skip
    proc = subprocess.Popen(
        cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 120
    while len(list((out / "jobs").rglob("*.json"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    kept = list((out / "jobs").rglob("*.json"))
    assert 2 <= len(kept) < 12
    assert all(json.loads(p.read_text())["job"]["status"] == "ok" for p in kept)
    assert not list(out.rglob("*.tmp"))
    again = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"{len(kept)} already done" in again.stdout
    assert len(list((out / "jobs").rglob("*.json"))) == 12


def test_retry_failed_runs_the_failed_jobs_again(tmp_path):
    args = [str(FAULTY), "--set", "c.Act.act.mode=raise", "--seeds", "1-2", "--duration", "1",
            "--no-plots", "--out", str(tmp_path / "c")]  # fmt: skip
    code, text = sweep(*args)
    assert code == 3 and "2 to run" in text
    first = {k: r["job"]["elapsed_s"] for k, r in reports(tmp_path / "c").items()}
    code, text = sweep(*args)
    assert code == 3 and "nothing to do" in text and "(2 failed)" in text
    code, text = sweep(*args, "--retry-failed")
    assert code == 3 and "2 to run" in text
    again = reports(tmp_path / "c")
    assert set(again) == set(first) and all(r["job"]["failure"] == "error" for r in again.values())
