"""A run that meets a fault at run time ends with its report, whatever the fault.

Through the CLI, as a user meets them: small specs in tmp_path with their block file and a
plant class (`faultyplant:Faulty`) beside them, each made to fail in one way — a block
raising, returning NaN into memory or calling sys.exit; the plant raising while starting,
advancing or summarising, or sensing a value of the wrong type, NaN, or without a channel. Every
one ends with exit code 1, one clear message on stderr (no Python traceback), the trace's
last record `end` with reason `error`, and the report written with outcome `error` and the
same message.
"""

from __future__ import annotations

import json
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app

PLANT = '''
"""A plant that fails the way its `fault` parameter says."""

from redcube.plants import Plant, channel, receptor


class Faulty(Plant):
    devices = {"S": receptor({"v": channel("float", "m")})}

    def __init__(self, request):
        super().__init__(request)
        self.fault = request.params.get("fault", "none")
        self.t_ms = 0
        if self.fault == "init":
            raise ConnectionError("no answer from the rig")  # FAULT init

    def sense(self, device):
        if self.fault == "wrong_type" and self.t_ms >= 20:
            return {"v": "0.5 m"}
        if self.fault == "missing_channel" and self.t_ms >= 20:
            return {"w": 0.5}
        if self.fault == "nan_reading" and self.t_ms >= 20:
            return {"v": float("nan")}
        return {"v": 0.01 * (1 + self.t_ms // 10)}

    def advance(self, ms):
        self.t_ms += ms
        if self.fault == "advance" and self.t_ms > 30:
            raise RuntimeError("the belt jammed")  # FAULT advance

    def summary(self):
        if self.fault == "summary":
            return {"ticks": self.t_ms // 0}  # FAULT summary
        return {"ticks": self.t_ms}
'''

BLOCKS = '''
"""A block that fails the way its `fault` parameter says, from its third value on."""

import math
import sys

from redcube.blocks import transition_block


def _inverse(value):
    return 1.0 / (value - 0.03)  # FAULT raise


@transition_block(reads={"value": "float"}, writes={"scaled": "float"}, params=("fault",))
def scale(value, fault):
    if value >= 0.03:
        if fault == "raise":
            return {"scaled": _inverse(value)}
        if fault == "nan":
            return {"scaled": math.nan}
        if fault == "exit":
            sys.exit(0)  # FAULT exit
    return {"scaled": 2.0 * value}
'''

SPEC = """
redcube: 1
name: faults
plant:
  model: faultyplant:Faulty
  params: {fault: PLANT_FAULT}
devices:
  S:
    kind: real_receptor
    period_ms: 10
    outputs:
      v: {type: float, unit: m}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          last: {type: float, unit: m, init: 0.0}
        inputs:
          x: {from: r.y}
        behaviours:
          Wait: {initial: not new(x), terminal: true}
          Use:
            initial: new(x)
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - {call: "faultyblocks:scale", in: {value: x.v}, params: {fault: BLOCK_FAULT}}
                set: {last: scaled}
      r:
        kind: virtual_receptor
        period_ms: 10
        inputs:
          z: {from: S}
        outputs:
          y: {to: c.x, fields: {v: {type: float, unit: m}}}
        behaviours:
          Idle: {initial: not new(z), terminal: true}
          Pass:
            initial: new(z)
            terminal: true
            transitions:
              - {target: y, set: {v: z.v}}
"""


@dataclass
class Ended:
    """What a run left: exit code, stdout, stderr, the trace's records, the report."""

    code: int
    stdout: str
    stderr: str
    trace: list[dict]
    report: dict
    folder: Path


def run_faulty(tmp_path: Path, *, plant: str = "none", block: str = "none") -> Ended:
    """Write the spec, its plant and block beside it, and run it for 0.1 s through the CLI."""
    (tmp_path / "faultyplant.py").write_text(textwrap.dedent(PLANT))
    (tmp_path / "faultyblocks.py").write_text(textwrap.dedent(BLOCKS))
    spec = tmp_path / "faults.yaml"
    spec.write_text(SPEC.replace("PLANT_FAULT", plant).replace("BLOCK_FAULT", block))
    report, trace = tmp_path / "report.json", tmp_path / "trace.jsonl"
    result = CliRunner().invoke(
        app,
        ["run", str(spec), "--duration", "0.1", "--report", str(report), "--trace", str(trace)],
    )
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    return Ended(
        result.exit_code,
        result.stdout,
        result.stderr,
        records,
        json.loads(report.read_text()),
        tmp_path,
    )


BLOCK_USE = '{call: "faultyblocks:scale"'


def place(path: Path, marker: str) -> str:
    """`file:line:col` of the first `marker` in the spec at `path` (where a run's error
    is located)."""
    lines = path.read_text().splitlines()
    number, line = next((i, t) for i, t in enumerate(lines, 1) if marker in t)
    return f"{path}:{number}:{line.index(marker) + 1}"


def line_of(path: Path, marker: str) -> str:
    """`file:line` of the line of `path` that carries the comment `# FAULT marker`."""
    lines = path.read_text().splitlines()
    number = next(i for i, text in enumerate(lines, 1) if text.endswith(f"# FAULT {marker}"))
    return f"{path.resolve()}:{number}"


def assert_ended_with_error(ended: Ended) -> str:
    """The common ending of every fault; returns the run's one message."""
    message = ended.report["message"]
    assert ended.code == 1, ended.stdout + ended.stderr
    assert ended.report["outcome"] == "error" and message
    assert ended.stderr.count("error: the run stopped: ") == 1
    assert f"error: the run stopped: {message}\n" in ended.stderr
    assert "Traceback" not in ended.stdout + ended.stderr
    end = ended.trace[-1]
    assert end["type"] == "end" and end["reason"] == "error" and end["message"] == message
    assert [r["type"] for r in ended.trace].count("end") == 1
    return message


def test_a_sound_run_ends_well(tmp_path):
    ended = run_faulty(tmp_path)
    assert ended.code == 0, ended.stderr
    assert ended.report["outcome"] == "duration" and ended.trace[-1]["reason"] == "duration"
    assert ended.report["plant"] == {"model": "faultyplant:Faulty", "ticks": 100}


def test_a_block_raising_names_time_place_inputs_and_the_users_line(tmp_path):
    message = assert_ended_with_error(run_faulty(tmp_path, block="raise"))
    assert message.startswith(
        f"{place(tmp_path / 'faults.yaml', BLOCK_USE)}: "
        "t = 0.030 s: a.c.Use: block 'scale' (faultyblocks:scale) raised "
        "ZeroDivisionError: float division by zero"
    )
    assert "\n  given: value=0.03, fault='raise'" in message
    assert f"\n  at {line_of(tmp_path / 'faultyblocks.py', 'raise')}: " in message
    assert message.endswith("return 1.0 / (value - 0.03)  # FAULT raise")


def test_a_block_returning_nan_into_memory_is_refused_at_the_write(tmp_path):
    message = assert_ended_with_error(run_faulty(tmp_path, block="nan"))
    assert message == (
        f"{place(tmp_path / 'faults.yaml', 'target: memory')}: "
        "t = 0.030 s: a.c.Use: refused to write memory.last = nan "
        "(result 'scaled' of block 'scale' (faultyblocks:scale)): "
        "expected a finite float, got nan"
    )


def test_a_block_calling_sys_exit_does_not_end_the_process(tmp_path):
    ended = run_faulty(tmp_path, block="exit")
    message = assert_ended_with_error(ended)
    assert message.startswith(
        f"{place(tmp_path / 'faults.yaml', BLOCK_USE)}: "
        "t = 0.030 s: a.c.Use: block 'scale' (faultyblocks:scale) raised SystemExit: 0"
    )
    assert message.endswith(
        f"\n  at {line_of(tmp_path / 'faultyblocks.py', 'exit')}: sys.exit(0)  # FAULT exit"
    )


def test_the_plant_raising_while_advancing(tmp_path):
    message = assert_ended_with_error(run_faulty(tmp_path, plant="advance"))
    assert message == (
        "t = 0.030 s: plant Faulty raised RuntimeError: the belt jammed while advancing\n"
        f"  at {line_of(tmp_path / 'faultyplant.py', 'advance')}: "
        'raise RuntimeError("the belt jammed")  # FAULT advance'
    )


def test_the_plant_raising_in_its_constructor(tmp_path):
    ended = run_faulty(tmp_path, plant="init")
    message = assert_ended_with_error(ended)
    assert message.startswith(
        "plant Faulty failed to start: ConnectionError: no answer from the rig\n"
        f"  at {line_of(tmp_path / 'faultyplant.py', 'init')}: "
    )
    assert ended.trace[0]["type"] == "header" and ended.trace[-1]["t_ms"] == 0


@pytest.mark.parametrize(
    ("fault", "problem"),
    [
        ("wrong_type", "channel 'v': expected float, got str"),
        ("missing_channel", "channels missing v; undeclared w"),
        ("nan_reading", "channel 'v': expected a finite float, got nan"),
    ],
)
def test_the_plant_sensing_what_the_device_does_not_give(tmp_path, fault, problem):
    message = assert_ended_with_error(run_faulty(tmp_path, plant=fault))
    assert message == (
        f"{place(tmp_path / 'faults.yaml', 'S:')}: t = 0.020 s: plant 'Faulty' gave device S "
        f"{problem}"
    )


def test_the_plant_raising_in_its_summary(tmp_path):
    ended = run_faulty(tmp_path, plant="summary")
    assert ended.code == 1 and "Traceback" not in ended.stdout + ended.stderr
    message = ended.report["message"]
    assert ended.report["outcome"] == "error"
    assert message.startswith(
        "t = 0.100 s: plant Faulty raised ZeroDivisionError: integer division or modulo by zero"
        " while summarising the run\n  at "
    )
    assert message.endswith('return {"ticks": self.t_ms // 0}  # FAULT summary')
    assert ended.stderr.startswith(f"error: the run stopped: {message}\n")


def test_the_plant_raising_in_its_summary_ends_the_trace_with_the_error(tmp_path):
    assert_ended_with_error(run_faulty(tmp_path, plant="summary"))
