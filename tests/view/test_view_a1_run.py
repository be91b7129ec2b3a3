"""The shared short run of the reference agent, read as a user reads it: the run's own
summary, `trace summary` (Pick and Place as spans), `trace plot` (the default set and
named fields) and the report's rounded numbers."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.runtime.trace import read_trace

PNG = b"\x89PNG\r\n\x1a\n"


def test_the_run_names_everything_it_wrote(a1_run) -> None:
    last = [line for line in a1_run.output.splitlines() if line.startswith("wrote ")]
    assert len(last) == 1
    for path in (a1_run.report_path, a1_run.trace, a1_run.video):
        assert str(path) in last[0]
    assert "overruns: steps whose compute time exceeded the subsystem's period" in " ".join(
        a1_run.output.split()
    )


def test_trace_summary_shows_pick_and_place_as_spans(a1_run) -> None:
    result = CliRunner().invoke(app, ["trace", "summary", str(a1_run.trace)])
    assert result.exit_code == 0, result.output
    timeline = next(line for line in result.output.splitlines() if line.startswith("c1:"))
    spans = re.findall(r"(\w+)(?: ×(\d+))? (\d+\.\d+)–(\d+\.\d+) s", timeline)
    names = [s[0] for s in spans]
    assert names[:4] == ["Idle", "Pick", "Place", "Idle"], timeline
    idle, pick, place = spans[0], spans[1], spans[2]
    assert int(idle[1]) > 100  # Idle ends at every step: merged into one span
    assert float(idle[3]) == float(pick[2]) and float(pick[3]) == float(place[2])
    assert 0.2 < float(pick[3]) - float(pick[2]) < 2.0
    data = read_trace(a1_run.trace)
    totals = data.behaviours["c1"]
    assert totals["Pick"].entries == 1 and totals["Place"].entries == 1
    assert sum(t.time_ms for t in totals.values()) == 6000


def test_trace_plot_default_set_of_the_reference_agent(a1_run, tmp_path: Path) -> None:
    out = tmp_path / "a1.png"
    result = CliRunner().invoke(app, ["trace", "plot", str(a1_run.trace), "-o", str(out)])
    assert result.exit_code == 0, result.output
    for field in ("c1.x_e.T_0E_c.z", "c1.memory.track_p", "c1.x_e.w_c", "c1.memory.STATUS"):
        assert field in result.output
    assert out.read_bytes()[:8] == PNG and out.stat().st_size > 40_000


def test_trace_plot_named_fields_of_the_reference_agent(a1_run, tmp_path: Path) -> None:
    out = tmp_path / "named.png"
    args = ["trace", "plot", str(a1_run.trace), "-o", str(out)]
    args += ["-f", "e1_1.y_c.T_0E_c", "-f", "e1_1.memory.theta_p", "-f", "r1_1.y_c.w"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == PNG


def test_the_report_numbers_are_rounded(a1_run) -> None:
    text = a1_run.report_path.read_text()
    long = [n for n in re.findall(r"-?\d+\.(\d+)", text) if len(n) > 3 and len(n.lstrip("0")) > 6]
    assert long == []
    cubes = a1_run.report["plant"]["cubes"]
    assert cubes and all(round(c["t_spawn_s"], 3) == c["t_spawn_s"] for c in cubes)
