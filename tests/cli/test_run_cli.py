"""`redcube run` as a user calls it: a spec without a plant, and bad input of every kind."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

COUNTER = str(SPECS / "examples" / "counter.yaml")


def test_run_without_a_plant_prints_a_summary_and_writes_report_and_trace(
    runner: CliRunner, tmp_path
):
    report, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    result = runner.invoke(
        app,
        [
            "run",
            COUNTER,
            "--duration",
            "2",
            "--seed",
            "7",
            "--report",
            str(report),
            "--trace",
            str(trace),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "2.000 s simulated" in result.output and "ticker" in result.output
    data = json.loads(report.read_text())
    assert data["sim_time_s"] == 2.0 and data["seed"] == 7
    assert data["subsystems"]["c"]["steps"] == 20 and data["subsystems"]["ticker"]["steps"] == 67
    assert data["final_memory"]["ticker"]["count"] == 67
    lines = trace.read_text().splitlines()
    assert json.loads(lines[0])["type"] == "header" and json.loads(lines[-1])["type"] == "end"


def test_quiet_prints_nothing(runner: CliRunner):
    result = runner.invoke(app, ["run", COUNTER, "--duration", "0.5", "--quiet"])
    assert result.exit_code == 0 and result.output == ""


def test_missing_spec_is_exit_1(runner: CliRunner, tmp_path):
    result = runner.invoke(app, ["run", str(tmp_path / "none.yaml")])
    assert result.exit_code == 1
    assert "spec file not found" in result.output and "Traceback" not in result.output


def test_invalid_spec_runs_nothing(runner: CliRunner, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        (SPECS / "examples" / "counter.yaml").read_text().replace("period_ms: 100", "period_ms: 0")
    )
    result = runner.invoke(app, ["run", str(bad)])
    assert result.exit_code == 1 and "nothing was run" in result.output


def test_outputs_into_a_missing_folder_make_it_as_docs_does(runner: CliRunner, tmp_path):
    report, trace = tmp_path / "no" / "r.json", tmp_path / "deep" / "er" / "t.jsonl"
    result = runner.invoke(app, ["run", COUNTER, "--report", str(report), "--trace", str(trace)])
    assert result.exit_code == 0 and report.is_file() and trace.is_file()
    docs = runner.invoke(app, ["docs", COUNTER, "-o", str(tmp_path / "d" / "c.md")])
    assert docs.exit_code == 0 and (tmp_path / "d" / "c.md").is_file()


def test_an_output_that_cannot_be_made_is_refused_before_running(runner: CliRunner, tmp_path):
    (tmp_path / "file").write_text("")
    result = runner.invoke(app, ["run", COUNTER, "--report", str(tmp_path / "file" / "r.json")])
    assert result.exit_code == 1 and "cannot write the report" in result.output
    assert "nothing was run" in result.output


def test_bad_scenario_file_is_a_located_error(runner: CliRunner, tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("seed: 1\nbelt:\n  sped_mps: {profile: constant, value: 0.08}\n")
    result = runner.invoke(app, ["run", str(SPECS / "agent_a1.yaml"), "--scenario", str(scenario)])
    assert result.exit_code == 1, result.output
    assert f"{scenario}:3:3" in result.output and "sped_mps" in result.output
    assert "Traceback" not in result.output


def test_missing_scenario_file_is_exit_1(runner: CliRunner, tmp_path):
    result = runner.invoke(
        app, ["run", str(SPECS / "agent_a1.yaml"), "--scenario", str(tmp_path / "x.yaml")]
    )
    assert result.exit_code == 1 and "not found" in result.output


def test_ctrl_c_keeps_the_trace_and_the_report(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    report, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "redcube.cli",
            "run",
            COUNTER,
            "--duration",
            "100000",
            "--report",
            str(report),
            "--trace",
            str(trace),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 30
    while time.time() < deadline and (not trace.exists() or trace.stat().st_size < 5000):
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert json.loads(report.read_text())["outcome"] == "interrupted"
    assert json.loads(trace.read_text().splitlines()[-1])["reason"] == "interrupted"


def test_gui_without_a_display_is_a_clear_error(runner: CliRunner, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    result = runner.invoke(app, ["run", str(SPECS / "agent_a1.yaml"), "--gui", "--duration", "0.1"])
    assert result.exit_code == 1 and "needs a display" in result.output
