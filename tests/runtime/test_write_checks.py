"""The checks of every value written to memory or to an output buffer (always on).

Each field gets one checker when the subsystem is compiled (`field_checker`): a fast path
for the usual representation of its kind, `conforms` for everything else. These tests
hold it to `conforms` kind by kind (NaN, infinities, enums out of range, ints given floats,
vectors of the wrong size, poses with NaN) and then through the interpreter: a bad value
written by a `set:` stops the run with a message that says when, where, what and from which
block — without `--debug`.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from redcube.runtime.compiled import WriteRefused, field_checker
from redcube.runtime.engine import Interpreter
from redcube.spec.types import ValueType, conforms
from tests.runtime.helpers import load

FLOAT = ValueType("float", unit="m")
INT = ValueType("int")
BOOL = ValueType("bool")
ENUM = ValueType("enum", values=("FREE", "BUSY"))
VECTOR = ValueType("vector", size=6)
POSE = ValueType("pose")
IMAGE = ValueType("image", shape=(4, 5, 3))


def pose_with(part: str, index: tuple[int, ...], value: float) -> pin.SE3:
    """A pose whose translation or rotation has `value` at `index`."""
    rotation, translation = np.eye(3), np.array([0.1, 0.2, 0.3])
    (translation if part == "translation" else rotation)[index] = value
    return pin.SE3(rotation, translation)


def vector_with(index: int, value: float) -> np.ndarray:
    vector = np.linspace(0.0, 1.0, 6)
    vector[index] = value
    return vector


GOOD = [
    (FLOAT, 1.5),
    (FLOAT, -0.0),
    (FLOAT, 1e308),
    (FLOAT, 2),
    (FLOAT, np.float64(0.25)),
    (FLOAT, np.float32(0.25)),
    (FLOAT, np.int64(7)),
    (INT, 3),
    (INT, -(2**70)),
    (INT, np.int32(3)),
    (BOOL, True),
    (BOOL, np.bool_(False)),
    (ENUM, "BUSY"),
    (VECTOR, np.zeros(6)),
    (VECTOR, np.full(6, 1e308)),
    (VECTOR, np.arange(6)),
    (VECTOR, np.zeros(6, dtype=np.float32)),
    (POSE, pin.SE3.Identity()),
    (POSE, pin.SE3.Random()),
    (POSE, pose_with("translation", (0,), 1e300)),
    (IMAGE, np.zeros((4, 5, 3), dtype=np.uint8)),
]

BAD = [
    (FLOAT, math.nan, "expected a finite float, got nan"),
    (FLOAT, math.inf, "expected a finite float, got inf"),
    (FLOAT, -math.inf, "expected a finite float, got -inf"),
    (FLOAT, np.float64("nan"), "expected a finite float, got nan"),
    (FLOAT, np.float32("inf"), "expected a finite float, got inf"),
    (FLOAT, "1.0", "expected float, got str"),
    (FLOAT, True, "expected float, got bool"),
    (FLOAT, None, "expected float, got NoneType"),
    (INT, 3.0, "expected int, got float 3.0"),
    (INT, math.nan, "expected int, got float nan"),
    (INT, np.float64(2.0), "expected int, got float64 2.0"),
    (INT, True, "expected int, got bool"),
    (BOOL, 1, "expected bool, got int"),
    (ENUM, "IDLE", "expected one of FREE, BUSY, got 'IDLE'"),
    (ENUM, "free", "expected one of FREE, BUSY"),
    (ENUM, 1, "expected an enum value (str), got int"),
    (ENUM, ["FREE"], "expected an enum value (str), got list"),
    (VECTOR, np.zeros(5), "expected 6 elements, got 5"),
    (VECTOR, np.zeros(7), "expected 6 elements, got 7"),
    (VECTOR, np.zeros((6, 1)), "expected a 1-D numpy array, got ndarray of shape (6, 1)"),
    (VECTOR, [0.0] * 6, "expected a 1-D numpy array, got list"),
    (VECTOR, vector_with(3, math.nan), "expected finite elements, got nan at [3]"),
    (VECTOR, vector_with(0, math.inf), "expected finite elements, got inf at [0]"),
    (VECTOR, vector_with(5, -math.inf), "got -inf at [5]"),
    (VECTOR, np.zeros(6, dtype=bool), "expected an array of numbers, got dtype bool"),
    (VECTOR, np.array(["a"] * 6), "expected an array of numbers"),
    (POSE, pose_with("translation", (1,), math.nan), "its translation has nan at [1]"),
    (POSE, pose_with("translation", (2,), math.inf), "its translation has inf at [2]"),
    (POSE, pose_with("rotation", (2, 1), math.nan), "its rotation has nan at [2, 1]"),
    (POSE, pose_with("rotation", (0, 0), -math.inf), "its rotation has -inf at [0, 0]"),
    (POSE, np.eye(4), "expected pinocchio.SE3, got ndarray"),
    (IMAGE, np.zeros((4, 6, 3), dtype=np.uint8), "expected shape (4, 5, 3), got (4, 6, 3)"),
    (IMAGE, np.zeros((4, 5, 3)), "expected a uint8 (H, W, 3) numpy array"),
]


def outcome_of(vtype: ValueType, value: object) -> str | None:
    """None when the field's checker lets the value through, else its problem."""
    check = field_checker(vtype, "memory", "x")
    try:
        back = check(value)
    except WriteRefused as exc:
        assert (exc.target, exc.name) == ("memory", "x") and exc.value is value
        return exc.problem
    assert back is value, "a checker hands the value itself back"
    return None


@pytest.mark.parametrize(("vtype", "value"), GOOD, ids=lambda x: str(x)[:24])
def test_fitting_values_pass_unchanged(vtype, value):
    assert conforms(vtype, value) is None
    assert outcome_of(vtype, value) is None


@pytest.mark.parametrize(("vtype", "value", "problem"), BAD, ids=lambda x: str(x)[:24])
def test_misfits_are_refused_with_their_reason(vtype, value, problem):
    refused = outcome_of(vtype, value)
    assert refused is not None and problem in refused
    assert refused == conforms(vtype, value)


ELEMENTS = st.floats(allow_nan=True, allow_infinity=True, width=64)
VALUES = st.one_of(
    ELEMENTS,
    st.integers(-(2**80), 2**80),
    st.booleans(),
    st.none(),
    st.sampled_from(["FREE", "BUSY", "IDLE", ""]),
    ELEMENTS.map(np.float64),
    hnp.arrays(np.float64, st.integers(0, 8), elements=ELEMENTS),
    hnp.arrays(np.int64, 6, elements=st.integers(-(2**40), 2**40)),
    st.tuples(
        hnp.arrays(np.float64, 3, elements=ELEMENTS), st.integers(0, 2), st.integers(0, 2)
    ).map(lambda x: pose_with("rotation", (x[1], x[2]), float(x[0][0]))),
    hnp.arrays(np.float64, 3, elements=ELEMENTS).map(lambda t: pin.SE3(np.eye(3), t)),
)


@given(value=VALUES, vtype=st.sampled_from([FLOAT, INT, BOOL, ENUM, VECTOR, POSE]))
def test_the_fast_path_agrees_with_conforms(value, vtype):
    assert outcome_of(vtype, value) == conforms(vtype, value)


BLOCKS = '''
"""Blocks that return what the test asks for, by name."""

import math

import numpy as np
import pinocchio as pin

from redcube.blocks import transition_block

VALUES = {
    "nan": math.nan,
    "inf": math.inf,
    "half": 0.5,
    "vector_nan": np.array([0.0, 1.0, math.nan, 0.0, 0.0, 0.0]),
    "vector_short": np.zeros(5),
    "pose_nan": pin.SE3(np.eye(3), np.array([0.0, math.nan, 0.0])),
    "enum_bad": "IDLE",
}


@transition_block(reads={}, writes={"out": "any"}, params=("what",))
def emit(what: str) -> dict:
    return {"out": VALUES[what]}
'''

SPEC = """
redcube: 1
name: writes
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          x: {type: TYPE}
          ok: {type: float, init: 0.0}
        inputs:
          got: {from: r.y}
        behaviours:
          Wait:
            initial: true
            terminal: false
            transitions:
              - target: memory
                blocks:
                  - {call: "testblocks:emit", id: source, params: {what: WHAT}}
                set: {ok: {value: 1.0}, x: out}
      r:
        kind: virtual_receptor
        period_ms: 10
        outputs:
          y: {to: c.got, fields: {v: {type: TYPE}}}
        behaviours:
          Send:
            initial: true
            terminal: false
            transitions:
              - target: y
                when: steps >= 3
                blocks:
                  - {call: "testblocks:emit", params: {what: SENT}}
                set: {v: out}
"""

INITS = {
    "float": "0.0",
    "int": "0",
    "enum, values: [FREE, BUSY]": "FREE",
    "vector, size: 6": "[0, 0, 0, 0, 0, 0]",
    "pose": "identity",
}


def place(path: Path, marker: str) -> str:
    """`file:line:col` of the first `marker` in the spec at `path` (where a run's error
    is located)."""
    lines = path.read_text().splitlines()
    number, line = next((i, t) for i, t in enumerate(lines, 1) if marker in t)
    return f"{path}:{number}:{line.index(marker) + 1}"


def run_spec(tmp_path, kind: str, what: str, sent: str = "half"):
    """Run SPEC with field x (and y.v) of `kind`; c writes `what` to memory.x at every
    step, r sends `sent` in y.v from its third step."""
    (tmp_path / "testblocks.py").write_text(textwrap.dedent(BLOCKS))
    text = SPEC.replace("x: {type: TYPE}", f"x: {{type: TYPE, init: {INITS[kind]}}}")
    text = text.replace("TYPE", kind).replace("WHAT", what).replace("SENT", sent)
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return Interpreter(load(path)).run(100)


@pytest.mark.parametrize(
    ("kind", "what", "shown", "problem"),
    [
        ("float", "nan", "nan", "expected a finite float, got nan"),
        ("float", "inf", "inf", "expected a finite float, got inf"),
        ("int", "half", "0.5", "expected int, got float 0.5"),
        (
            "enum, values: [FREE, BUSY]",
            "enum_bad",
            "'IDLE'",
            "expected one of FREE, BUSY, got 'IDLE'",
        ),
        (
            "vector, size: 6",
            "vector_nan",
            "array([ 0.,  1., nan,  0.,  0.,  0.])",
            "expected finite elements, got nan at [2]",
        ),
        (
            "vector, size: 6",
            "vector_short",
            "array([0., 0., 0., 0., 0.])",
            "expected 6 elements, got 5",
        ),
        (
            "pose",
            "pose_nan",
            "pose(xyz=0, nan, 0)",
            "expected a finite pose, its translation has nan at [1]",
        ),
    ],
)
def test_a_bad_value_from_a_block_stops_the_run_at_its_write(tmp_path, kind, what, shown, problem):
    outcome = run_spec(tmp_path, kind, what)
    assert outcome.reason == "error" and outcome.t_ms == 0
    assert outcome.message == (
        f"{place(tmp_path / 'spec.yaml', 'target: memory')}: "
        f"t = 0.000 s: a.c.Wait: refused to write memory.x = {shown} "
        f"(result 'out' of block 'source' (testblocks:emit)): {problem}"
    )


def test_a_bad_value_written_to_an_output_buffer_names_the_buffer(tmp_path):
    outcome = run_spec(tmp_path, "float", "half", sent="nan")
    assert outcome.reason == "error" and outcome.t_ms == 20  # steps >= 3: the third step
    assert outcome.message.startswith(
        f"{place(tmp_path / 'spec.yaml', 'target: y')}: "
        "t = 0.020 s: a.r.Send: refused to write y.v = nan "
    )
    assert "block 'emit' (testblocks:emit)" in outcome.message


def test_good_values_run_on(tmp_path):
    outcome = run_spec(tmp_path, "float", "half")
    assert outcome.reason == "duration", outcome.message


def test_the_write_checks_need_no_debug_and_say_the_same_with_it(tmp_path):
    """The block here declares its result `any`, so with --debug its contract check lets the
    NaN through and the write check refuses it, as without --debug."""
    outcome = run_spec(tmp_path, "float", "nan")
    assert outcome.reason == "error" and "memory.x = nan" in outcome.message
    debug = Interpreter(load(tmp_path / "spec.yaml"), check_contracts=True).run(100)
    assert debug.message == outcome.message


# -- a plant's readings: the same fast path before check_sensed ---------------------------
def _device(**channels: ValueType):
    from redcube.spec import ir

    return ir.Device(
        name="D",
        kind="real_receptor",
        period_ms=1,
        inputs={},
        outputs={ch: ir.Field(ch, vtype) for ch, vtype in channels.items()},
        params={},
    )


READING_TYPES = {"f": FLOAT, "i": INT, "b": BOOL, "e": ENUM, "v": VECTOR, "p": POSE, "img": IMAGE}


@given(
    reading=st.dictionaries(
        st.sampled_from([*READING_TYPES, "extra"]),
        st.one_of(VALUES, st.just(np.zeros((4, 5, 3), dtype=np.uint8))),
        max_size=8,
    )
)
def test_a_reading_the_fast_path_accepts_is_one_check_sensed_accepts(reading):
    from redcube.runtime.engine import _accepted, channel_checks, check_sensed

    device = _device(**READING_TYPES)
    if _accepted(channel_checks(device), reading):
        assert check_sensed(device, reading) is None


def test_the_fast_path_accepts_the_usual_reading_and_hands_the_rest_to_check_sensed():
    from redcube.runtime.engine import _accepted, channel_checks, check_sensed

    device = _device(m=VECTOR, w=FLOAT)
    checks = channel_checks(device)
    assert _accepted(checks, {"m": np.zeros(6), "w": 0.08})
    for reading in (
        {"m": np.zeros(6)},  # a channel missing
        {"m": np.zeros(6), "w": 0.08, "x": 1.0},  # one undeclared
        {"m": vector_with(2, math.nan), "w": 0.08},  # not finite
        {"m": np.zeros(6), "w": math.inf},
        {"m": np.zeros(5), "w": 0.08},  # the wrong size
    ):
        assert not _accepted(checks, reading)
        assert check_sensed(device, reading) is not None
    # not accepted by the fast path, yet it fits: check_sensed decides
    odd = {"m": np.zeros(6, dtype=np.float32), "w": np.float64(0.08)}
    assert not _accepted(checks, odd) and check_sensed(device, odd) is None
