"""The CLI's last boundary: nothing but Ctrl-C leaves a command as an exception."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.runtime import trace
from redcube.spec import load
from redcube.view import series

SPEC = str(Path(__file__).resolve().parents[2] / "specs" / "examples" / "counter.yaml")

# the commands import the library when they run, so the library's own function is broken
COMMANDS = [
    (load, "check_spec", ["validate", SPEC]),
    (load, "check_spec", ["run", SPEC]),
    (load, "check_spec", ["diagram", SPEC, "--out", "OUT"]),
    (load, "check_spec", ["docs", SPEC]),
    (trace, "read_trace", ["trace", "summary", SPEC]),
    (series, "read_fields", ["trace", "plot", SPEC]),
]
FAULTS = [
    ValueError("bad value"),
    OSError(36, "File name too long", "x" * 400),
    RecursionError("maximum recursion depth exceeded"),
    MemoryError(),
    SystemExit(0),
    ZeroDivisionError("division by zero"),
]


@pytest.mark.parametrize(
    ("module", "name", "args"), COMMANDS, ids=lambda c: getattr(c, "__name__", None)
)
@pytest.mark.parametrize("fault", FAULTS, ids=lambda f: type(f).__name__)
def test_no_exception_leaves_a_command(
    module, name: str, args: list[str], fault: BaseException, monkeypatch, tmp_path: Path
) -> None:
    def broken(*a: object, **k: object) -> None:
        raise fault

    monkeypatch.setattr(module, name, broken)
    args = [str(tmp_path / "out") if a == "OUT" else a for a in args]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 1, result.output
    assert isinstance(result.exception, SystemExit) or result.exception is None
    assert "Traceback" not in result.output and "error:" in result.output
    assert len(max(result.output.splitlines(), key=len)) < 400  # long names are cut


def test_ctrl_c_is_not_swallowed(monkeypatch) -> None:
    def interrupted(*a: object, **k: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(load, "check_spec", interrupted)
    result = CliRunner().invoke(app, ["validate", SPEC])
    assert result.exit_code != 0 and result.exit_code != 1


def test_output_read_by_something_that_stops_reading_ends_quietly():
    # `redcube validate A B ... | head -1`: the reader closes the pipe after one line
    import subprocess
    import sys

    proc = subprocess.Popen(
        [sys.executable, "-m", "redcube.cli", "validate", *[SPEC] * 30],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None and proc.stderr is not None
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read()
    proc.wait(timeout=120)
    assert first.startswith(SPEC) and "valid" in first
    assert err == "", err  # no "ended by sys.exit", no "Broken pipe", no traceback
    assert proc.returncode == 1
