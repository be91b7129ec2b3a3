"""Every shipped example runs as a user runs it: `redcube run FILE`, nothing else."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "specs" / "examples").glob("*.yaml"))


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("spec", EXAMPLES, ids=lambda p: p.stem)
def test_the_example_runs_alone(spec: Path, tmp_path: Path) -> None:
    report = tmp_path / "report.json"
    result = CliRunner().invoke(app, ["run", str(spec), "--report", str(report)])
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    assert f"ran {spec}" in result.output
    data = json.loads(report.read_text())
    assert data["outcome"] in ("duration", "finished") and data["message"] is None
    assert data["sim_time_s"] > 0
    if "plant" in data:  # a plant's effectors leave a record of what they were told
        assert data["plant"]["model"]
