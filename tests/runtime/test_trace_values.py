"""Whatever a run carries, its trace stays valid JSON Lines."""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin

from redcube.runtime.trace import TraceWriter
from redcube.runtime.values import to_json


def test_non_finite_numbers_and_odd_objects_become_text() -> None:
    value = {
        "x": float("nan"),
        "v": np.array([1.0, math.inf, -math.inf]),
        "s": {3, 1},
        "k": {1: "one"},
        "pose": pin.SE3.Identity(),
        "none": None,
    }
    shown = to_json(value)
    assert shown["x"] == "nan" and shown["v"] == [1.0, "inf", "-inf"]
    assert shown["s"] == "{1, 3}" and shown["k"] == {"1": "one"} and shown["none"] is None
    json.loads(json.dumps(shown, allow_nan=False))  # strict JSON: no NaN tokens


def test_the_trace_is_valid_json_whatever_is_written(tmp_path) -> None:
    path = tmp_path / "t.jsonl"
    writer = TraceWriter(path, header={"odd": object(), "nan": to_json(float("nan"))})
    writer.actuate(0, "M1", {"u": float("nan"), "set": {1}})
    writer.end(1, "error", "stopped")
    for line in path.read_text().splitlines():
        json.loads(line, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
