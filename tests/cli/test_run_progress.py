"""What `redcube run` tells while it runs and at its end: progress lines off a terminal,
the summary's rounded numbers and its note on compute times and overruns, the paths of
everything written."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.cli.run import COMPUTE_NOTE, ProgressLines
from redcube.runtime.session import rounded
from tests.conftest import SPECS

COUNTER = str(SPECS / "examples" / "counter.yaml")
TRAFFIC = str(SPECS / "examples" / "traffic_light.yaml")


class _Interp:
    """What a progress callback reads of the interpreter."""

    def __init__(self, duration_ms: int | None, plant_text: str = "") -> None:
        self.duration_ms = duration_ms
        text = plant_text
        self.plant = type("P", (), {"progress_text": lambda self: text})() if text else None


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_progress_lines_come_every_ten_seconds_of_wall_time() -> None:
    lines: list[str] = []
    clock = _Clock()
    progress = ProgressLines(lambda text, **_: lines.append(text), clock=clock)
    interp = _Interp(90_000, "red cubes binned 2/3")
    for k in range(1, 181):  # half a simulated second per second of wall time
        clock.now += 1
        progress(k * 500, interp)
    assert len(lines) == 18  # one per 10 s of the 180 s
    assert lines[0] == (
        "t = 5.0 s of 90 s simulated (6 %), 10 s elapsed, about 2 min 50 s left; "
        "red cubes binned 2/3"
    )
    assert lines[-1].startswith("t = 90.0 s of 90 s simulated (100 %), 3 min 0 s elapsed")


def test_progress_lines_without_a_known_duration_or_plant() -> None:
    lines: list[str] = []
    clock = _Clock()
    progress = ProgressLines(lambda text, **_: lines.append(text), clock=clock)
    clock.now += 12
    progress(3000, _Interp(None))
    assert lines == ["t = 3.0 s, 12 s elapsed"]


def test_a_short_run_off_a_terminal_prints_no_progress_and_names_its_outputs(
    tmp_path: Path,
) -> None:
    report, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    result = CliRunner().invoke(
        app, ["run", COUNTER, "--duration", "2", "--report", str(report), "--trace", str(trace)]
    )
    assert result.exit_code == 0, result.output
    assert "t = " not in result.output  # it took less than 10 s
    assert result.stdout.splitlines()[-1] == f"wrote report {report}, trace {trace}"
    assert " ".join(COMPUTE_NOTE.split()[:6]) in result.stdout


def test_quiet_names_nothing(tmp_path: Path) -> None:
    report = tmp_path / "r.json"
    result = CliRunner().invoke(
        app, ["run", COUNTER, "--duration", "1", "--report", str(report), "--quiet"]
    )
    assert result.exit_code == 0 and result.output == "" and report.is_file()


def test_the_summary_explains_compute_times_and_overruns() -> None:
    assert "CPU time of one step" in COMPUTE_NOTE
    assert "exceeded the subsystem's period" in COMPUTE_NOTE
    assert "the plant, the video and the trace are not in it" in COMPUTE_NOTE


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (2.9210000000000003, 2.921),
        (61.234000000000002, 61.234),
        (1234.5678, 1234.568),  # a time keeps its milliseconds
        (0.000123456789, 0.000123457),
        (4.53219876, 4.5322),
        (1.837e-06, 1.837e-06),
        (0.0, 0.0),
        (7, 7),
        (True, True),
    ],
)
def test_report_numbers_are_rounded_to_the_stated_precision(value, expected) -> None:
    assert rounded({"a": [value]}) == {"a": [expected]}
    assert type(rounded(value)) is type(value)


def test_nan_stays_nan() -> None:
    assert math.isnan(rounded(float("nan")))


def _long_floats(text: str) -> list[str]:
    """Numbers in a JSON text with more than 6 significant digits after the point and more
    than 3 decimals: what rounding leaves out."""
    out = []
    for number in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", text):
        mantissa = number.split("e")[0].lstrip("-")
        digits = mantissa.replace(".", "").lstrip("0")
        decimals = len(mantissa.split(".")[1])
        if len(digits) > 6 and decimals > 3:
            out.append(number)
    return out


def test_the_report_file_holds_rounded_numbers(tmp_path: Path) -> None:
    report = tmp_path / "r.json"
    result = CliRunner().invoke(app, ["run", TRAFFIC, "--report", str(report), "--quiet"])
    assert result.exit_code == 0, result.output
    text = report.read_text()
    assert _long_floats(text) == []
    assert json.loads(text)["sim_time_s"] == 60.0
    assert _long_floats('{"t": 2.9210000000000003, "u": 0.1234567}') == [
        "2.9210000000000003",
        "0.1234567",
    ]
