from __future__ import annotations

from pathlib import Path

import typer
from typer.testing import CliRunner

from redcube import __version__
from redcube.cli.main import app

COUNTER_SPEC = str(Path(__file__).resolve().parents[2] / "specs" / "examples" / "counter.yaml")


def test_version(runner: CliRunner) -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert __version__ in result.output


def test_missing_file_is_exit_1(runner: CliRunner, tmp_path) -> None:
    result = runner.invoke(app, ["validate", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 1
    assert "spec file not found" in result.output


def test_usage_error_is_exit_2(runner: CliRunner) -> None:
    result = runner.invoke(app, ["validate"])
    assert result.exit_code == 2


def test_quiet_prints_problems_and_the_verdict_as_its_help_says(runner: CliRunner) -> None:
    quiet = next(p for p in typer.main.get_command(app).commands["validate"].params
                 if p.name == "quiet")
    assert quiet.help == "Print only problems and each spec's verdict, not the facts."
    full = runner.invoke(app, ["validate", COUNTER_SPEC])
    result = runner.invoke(app, ["validate", "-q", COUNTER_SPEC])
    assert full.exit_code == result.exit_code == 0
    assert result.output.splitlines() == [full.output.splitlines()[0]]
    assert result.output.startswith(f"{COUNTER_SPEC}: valid: ")
    assert len(full.output.splitlines()) > 1  # the facts -q leaves out
