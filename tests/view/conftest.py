"""One short run of the reference agent, shared by every test that looks at a run: its
trace, report, video and Rerun recording come from the same 6 s of simulated time (the
short scenario's first red cube is picked at about 2.2 s and released over the container
at about 4.3 s). It is the run docs/figures/refresh.py makes the user guide's pictures of.

The recording is written only when the rerun extra is installed; the tests that read it
are skipped otherwise.
"""

from __future__ import annotations

import importlib.util
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.view.rerun_log import rerun_available
from tests.conftest import ROOT, SPECS


def _refresh_script():
    """docs/figures/refresh.py, whose run this is (the user guide's pictures come from it)."""
    path = ROOT / "docs" / "figures" / "refresh.py"
    spec = importlib.util.spec_from_file_location("docs_figures_refresh", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


REFRESH = _refresh_script()


@dataclass
class A1Run:
    folder: Path
    trace: Path
    report_path: Path
    video: Path
    rerun: Path | None
    output: str
    report: dict[str, Any]


@pytest.fixture(scope="session")
def a1_run(tmp_path_factory) -> A1Run:
    folder = tmp_path_factory.mktemp("a1_run")
    trace, report, video = folder / "trace.jsonl", folder / "report.json", folder / "run.mp4"
    rerun = folder / "run.rrd" if rerun_available() else None
    args = [*REFRESH.run_args(SPECS, trace, video), "--report", str(report)]
    if rerun is not None:
        args += ["--rerun", str(rerun)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    return A1Run(folder, trace, report, video, rerun, result.output, json.loads(report.read_text()))
