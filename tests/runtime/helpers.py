"""Writing specs for runtime tests and running them to a list of trace records."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from redcube.runtime.engine import Interpreter
from redcube.runtime.trace import TraceWriter
from redcube.spec.load import check_spec

HERE = Path(__file__).resolve().parent


def write_spec(tmp_path: Path, text: str, name: str = "spec.yaml") -> Path:
    shutil.copy(HERE / "blocks_for_tests.py", tmp_path / "blocks_for_tests.py")
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def load(path: Path):
    result = check_spec(path, load_code=True)
    assert result.ok, "\n".join(d.render(False) for d in result.diagnostics)
    return result.system


def run_trace(
    path: Path, duration_ms: int, *, check: bool = True
) -> tuple[list[dict], Interpreter]:
    system = load(path)
    trace_path = path.with_suffix(".jsonl")
    trace = TraceWriter(trace_path, header={"spec": "x"})
    interp = Interpreter(system, trace=trace, check_contracts=check)
    interp.run(duration_ms)
    records = [json.loads(line) for line in trace_path.read_text().splitlines()]
    return records, interp


def steps_of(records: list[dict], sub: str | None = None) -> list[dict]:
    return [r for r in records if r["type"] == "step" and (sub is None or r["sub"] == sub)]


def without_timing(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "compute_us"} for r in records]
