from __future__ import annotations

from typer.testing import CliRunner

from redcube import __version__
from redcube.cli.main import app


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
