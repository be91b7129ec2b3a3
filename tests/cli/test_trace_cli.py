"""`redcube trace summary` and `redcube trace plot`, on traces of the traffic light (a run
of its scripted plant takes a second) and on traces written by hand.

The summary of the traffic light's first 30 s is a golden file; after an intended change,
regenerate it with

    REDCUBE_UPDATE_GOLDEN=1 python -m pytest tests/cli/test_trace_cli.py

and review the diff of tests/cli/golden/ before committing it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.runtime.trace import read_trace
from tests.conftest import SPECS

GOLDEN = Path(__file__).resolve().parent / "golden" / "trace_summary_traffic_light.txt"
UPDATE = os.environ.get("REDCUBE_UPDATE_GOLDEN") == "1"
TRAFFIC = SPECS / "examples" / "traffic_light.yaml"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def traffic_trace(tmp_path_factory) -> Path:
    trace = tmp_path_factory.mktemp("traffic") / "trace.jsonl"
    result = CliRunner().invoke(
        app, ["run", str(TRAFFIC), "--duration", "30", "--trace", str(trace), "--quiet"]
    )
    assert result.exit_code == 0, result.output
    return trace


def _write(path: Path, records: list[dict]) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


def _step(t: int, sub: str, behaviour: str, selected: bool, **extra) -> dict:
    return {
        "type": "step",
        "t_ms": t,
        "sub": sub,
        "behaviour": behaviour,
        "steps": 1,
        "selected": selected,
        "ended": True,
        **extra,
    }


HEADER = {
    "type": "header",
    "spec": "s.yaml",
    "seed": 1,
    "base_step_ms": 10,
    "subsystems": {"c": 10},
}


# -- summary -------------------------------------------------------------------------------


def test_summary_of_the_traffic_light_is_the_golden(traffic_trace: Path) -> None:
    result = CliRunner().invoke(app, ["trace", "summary", str(traffic_trace)])
    assert result.exit_code == 0, result.output
    text = result.stdout.replace(str(TRAFFIC), "<spec>")
    if UPDATE:
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        GOLDEN.write_text(text, encoding="utf-8")
    assert GOLDEN.is_file(), "no golden; run with REDCUBE_UPDATE_GOLDEN=1"
    assert text == GOLDEN.read_text(encoding="utf-8")


def test_consecutive_selections_of_one_behaviour_are_one_span(traffic_trace: Path) -> None:
    data = read_trace(traffic_trace)
    controller = data.timelines["controller"]
    # Rest ends at every step (terminal: true) and is selected again: one span of 50 entries
    assert [(s.behaviour, s.entries) for s in controller] == [
        ("Rest", 50),
        ("Start", 1),
        ("Cycle", 1),
        ("Rest", 70),
        ("Start", 1),
        ("Cycle", 1),
    ]
    assert (controller[0].start_ms, controller[0].end_ms) == (0, 5000)
    assert all(a.end_ms == b.start_ms for a, b in zip(controller, controller[1:], strict=False))
    rest = data.behaviours["controller"]["Rest"]
    assert (rest.entries, rest.spans, rest.steps, rest.time_ms) == (120, 2, 120, 12000)
    # the lamps alternate Hold and Switch at every step: nothing to merge
    assert len(data.timelines["lamps"]) == 600
    # totals of every subsystem cover the whole run
    for sub, behaviours in data.behaviours.items():
        assert sum(b.time_ms for b in behaviours.values()) == 30000, sub


def test_spans_totals_and_cut_by_the_end_record(tmp_path: Path) -> None:
    trace = _write(
        tmp_path / "t.jsonl",
        [
            HEADER | {"layout": {"c": {"behaviours": ["Idle", "Pick", "Never"]}}},
            _step(0, "c", "Idle", True),
            _step(10, "c", "Idle", True),
            _step(20, "c", "Pick", True),
            _step(30, "c", "Pick", False),
            _step(40, "c", "Idle", True),
            {"type": "end", "t_ms": 45, "reason": "error", "message": "boom"},
        ],
    )
    data = read_trace(trace)
    spans = [(s.behaviour, s.start_ms, s.end_ms, s.steps, s.entries) for s in data.timelines["c"]]
    assert spans == [("Idle", 0, 20, 2, 2), ("Pick", 20, 40, 2, 1), ("Idle", 40, 45, 1, 1)]
    totals = {b: (t.entries, t.spans, t.steps, t.time_ms) for b, t in data.behaviours["c"].items()}
    assert totals == {"Idle": (3, 2, 3, 25), "Pick": (1, 1, 2, 20), "Never": (0, 0, 0, 0)}
    result = CliRunner().invoke(app, ["trace", "summary", str(trace)])
    assert result.exit_code == 0, result.output
    assert "ended by error" in result.output and "boom" in result.output
    assert "Idle ×2 0.000–0.020 s │ Pick 0.020–0.040 s │ Idle 0.040–0.045 s" in result.output
    assert "Never" in result.output  # declared, never entered: listed with 0


def test_a_trace_cut_by_a_crash_is_read_up_to_the_cut(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    _write(trace, [HEADER, _step(0, "c", "Idle", True), _step(10, "c", "Idle", True)])
    trace.write_text(trace.read_text() + '{"type": "step", "t_ms": 2', encoding="utf-8")
    result = CliRunner().invoke(app, ["trace", "summary", str(trace)])
    assert result.exit_code == 0, result.output
    assert "cut short (no end record)" in result.output
    assert "Idle ×2 0.000–0.020 s" in result.output


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", "trace file is empty"),
        ("not json\n", "not a redcube trace"),
        ('{"type": "step"}\n', "does not start with a header"),
    ],
)
def test_not_a_trace_is_one_located_error(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "t.jsonl"
    path.write_text(content, encoding="utf-8")
    for command in ("summary", "plot"):
        result = CliRunner().invoke(app, ["trace", command, str(path)])
        assert result.exit_code == 1 and message in result.output, result.output
        assert "Traceback" not in result.output


# -- plot ----------------------------------------------------------------------------------


def test_plot_without_fields_draws_the_memory_fields_that_change(
    traffic_trace: Path, tmp_path: Path
) -> None:
    out = tmp_path / "plot.png"
    result = CliRunner().invoke(app, ["trace", "plot", str(traffic_trace), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == PNG and out.stat().st_size > 20_000
    assert "controller.memory.phase" in result.output
    assert "controller.memory.green_min" not in result.output  # a constant is left out


def test_plot_of_named_fields_as_png_and_svg(traffic_trace: Path, tmp_path: Path) -> None:
    for name in ("named.png", "named.svg"):
        out = tmp_path / name
        result = CliRunner().invoke(
            app,
            [
                "trace",
                "plot",
                str(traffic_trace),
                "--field",
                "controller.memory.elapsed",
                "--field",
                "controller.y_l.red,controller.y_l.green",
                "--field",
                "lamps.x_c.amber",
                "-o",
                str(out),
            ],
        )
        assert result.exit_code == 0, result.output
        assert f"wrote {out}" in result.output
    assert (tmp_path / "named.png").read_bytes()[:8] == PNG
    svg = (tmp_path / "named.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "controller.memory.elapsed" in svg


def test_plot_default_output_is_beside_the_trace(traffic_trace: Path, tmp_path: Path) -> None:
    trace = tmp_path / "copy.jsonl"
    trace.write_bytes(traffic_trace.read_bytes())
    result = CliRunner().invoke(
        app, ["trace", "plot", str(trace), "-f", "button.memory.was_pressed"]
    )
    assert result.exit_code == 0, result.output
    assert (tmp_path / "copy.png").read_bytes()[:8] == PNG


@pytest.mark.parametrize(
    ("field", "expected"),
    [
        ("controler.memory.phase", "did you mean 'controller'?"),
        ("controller.memroy.phase", "did you mean 'memory'?"),
        ("controller.memory.phse", "did you mean 'phase'?"),
        ("controller.y_l.gren", "did you mean 'green'?"),
        ("button.x_B.pressed", "filled by the device B1"),
        ("controller.memory.phase.x", "an enum has no components"),
        ("controller.phase", "is not a field path"),
    ],
)
def test_bad_field_names_are_refused_with_did_you_mean(
    traffic_trace: Path, tmp_path: Path, field: str, expected: str
) -> None:
    out = tmp_path / "bad.png"
    result = CliRunner().invoke(
        app, ["trace", "plot", str(traffic_trace), "-f", field, "-o", str(out)]
    )
    assert result.exit_code == 1
    assert expected in result.output, result.output
    assert "Traceback" not in result.output and not out.exists()


@pytest.mark.parametrize(
    ("out", "expected"),
    [("plot.txt", "name a .png, .svg or .pdf file"), ("file/plot.png", "cannot write the plot")],
)
def test_plot_output_paths_are_checked_first(
    traffic_trace: Path, tmp_path: Path, out: str, expected: str
) -> None:
    (tmp_path / "file").write_text("")
    result = CliRunner().invoke(
        app, ["trace", "plot", str(traffic_trace), "-o", str(tmp_path / out)]
    )
    assert result.exit_code == 1 and expected in result.output, result.output


def test_a_missing_output_folder_is_made(traffic_trace: Path, tmp_path: Path) -> None:
    out = tmp_path / "new" / "deeper" / "plot.svg"
    result = CliRunner().invoke(app, ["trace", "plot", str(traffic_trace), "-o", str(out)])
    assert result.exit_code == 0 and out.is_file(), result.output


def test_plot_of_an_old_trace_needs_named_fields(tmp_path: Path) -> None:
    trace = _write(
        tmp_path / "old.jsonl",
        [
            HEADER,
            _step(0, "c", "Idle", True, memory={"n": 1}),
            _step(10, "c", "Idle", True, memory={"n": 2}),
        ],
    )
    result = CliRunner().invoke(app, ["trace", "plot", str(trace)])
    assert result.exit_code == 1 and "name the fields with --field" in result.output
    result = CliRunner().invoke(app, ["trace", "plot", str(trace), "-f", "c.memory.n"])
    assert result.exit_code == 0, result.output
    result = CliRunner().invoke(app, ["trace", "plot", str(trace), "-f", "c.memory.m"])
    assert result.exit_code == 1 and "not in the trace" in result.output
