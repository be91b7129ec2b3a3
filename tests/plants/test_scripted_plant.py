"""The scripted plant: every timeline kind, the recorded effectors, and its scenario checks.

The plant is driven here as the interpreter drives it (`sense`, `actuate`, `advance`), with
devices built by hand, so these tests need no spec; bad scenarios are checked through
`ScriptedPlant.check`, as `redcube validate` and `redcube run` call it.
"""

from __future__ import annotations

import json
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from redcube.errors import Diagnostic
from redcube.plants.base import (
    REAL_EFFECTOR,
    REAL_RECEPTOR,
    PlantRequest,
    Problem,
    SpecDevice,
    channel,
)
from redcube.plants.scripted import ScriptedPlant

MODES = ("IDLE", "RUN", "FAULT")
DEVICES = {
    "button": SpecDevice("button", REAL_RECEPTOR, 20, {}, {"pressed": channel("bool")}, {}),
    "probe": SpecDevice(
        "probe",
        REAL_RECEPTOR,
        10,
        {},
        {
            "temp": channel("float", "degC"),
            "count": channel("int"),
            "mode": channel("enum", values=MODES),
            "v": channel("vector", "m", size=3),
            "pose": channel("pose"),
            "image": channel("image", shape=(4, 6, 3)),
        },
        {},
    ),
    "lamps": SpecDevice(
        "lamps",
        REAL_EFFECTOR,
        50,
        {"red": channel("bool"), "green": channel("bool")},
        {},
        {},
    ),
    "arm": SpecDevice(
        "arm",
        REAL_EFFECTOR,
        1,
        {"target": channel("vector", "rad", size=2)},
        {"position": channel("float", "rad")},
        {},
    ),
}


def write(folder: Path, text: str, name: str = "s.yaml") -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


def start(folder: Path | None, text: str | None = None, seed: int | None = None) -> ScriptedPlant:
    """A plant on DEVICES with the scenario `text` (None: no scenario)."""
    scenario = None if text is None or folder is None else write(folder, text)
    return ScriptedPlant(PlantRequest(devices=DEVICES, scenario=scenario, seed=seed))


def sampled(plant: ScriptedPlant, device: str, ch: str, times_ms: list[int]) -> list[Any]:
    """The channel's value at each of the (increasing) times, moving the plant's clock."""
    out = []
    for t in times_ms:
        plant.advance(t - plant.now_ms)
        out.append(plant.sense(device)[ch])
    return out


# -- the contract --------------------------------------------------------------------------
def test_the_plant_mirrors_the_spec_devices_and_reads_a_scenario() -> None:
    assert ScriptedPlant.accepts_scenario
    assert not ScriptedPlant.supports_gui and not ScriptedPlant.supports_video
    declared = ScriptedPlant.declare_devices({}, DEVICES)
    assert list(declared) == list(DEVICES)
    for name, decl in declared.items():
        spec = DEVICES[name]
        assert (decl.kind, dict(decl.inputs), dict(decl.outputs)) == (
            spec.kind,
            dict(spec.inputs),
            dict(spec.outputs),
        )
        assert decl.periods is None and decl.params is None


def test_check_refuses_an_image_without_shape_and_any_plant_parameter() -> None:
    camera = SpecDevice("cam", REAL_RECEPTOR, 40, {}, {"frame": channel("image")}, {})
    problems = ScriptedPlant.check(PlantRequest(params={"gain": 2}, devices={"cam": camera}))
    assert [(type(p), p.path) for p in problems] == [
        (Problem, ("devices", "cam", "outputs", "frame")),
        (Problem, ("plant", "params", "gain")),
    ]
    assert problems[0].message == (
        "image channel cam.frame has no shape: the scripted plant gives a black image of the "
        "declared shape"
    )
    assert problems[1].message == "the scripted plant reads no parameter 'gain'"
    assert ScriptedPlant.check(PlantRequest(devices=DEVICES)) == []


def test_without_a_scenario_every_channel_gives_its_type_default() -> None:
    plant = start(None)
    assert plant.seed == 0 and plant.duration_ms() is None and not plant.finished
    assert plant.sense("button") == {"pressed": False}
    probe = plant.sense("probe")
    assert list(probe) == ["temp", "count", "mode", "v", "pose", "image"]
    assert type(probe["temp"]) is float and probe["temp"] == 0.0
    assert type(probe["count"]) is int and probe["count"] == 0
    assert probe["mode"] == "IDLE"
    assert probe["v"].dtype == float and probe["v"].tolist() == [0.0, 0.0, 0.0]
    assert isinstance(probe["pose"], pin.SE3) and probe["pose"].isIdentity()
    image = probe["image"]
    assert image.dtype == np.uint8 and image.shape == (4, 6, 3) and not image.any()
    assert plant.sense("arm") == {"position": 0.0}
    assert plant.sense("lamps") is None  # an effector with nothing to report


def test_sensed_values_are_fresh_copies(tmp_path: Path) -> None:
    plant = start(tmp_path, "devices: {probe: {v: {constant: [1, 2, 3]}}}")
    first = plant.sense("probe")
    first["v"][0] = 99.0
    first["image"][0, 0, 0] = 255
    first["pose"].translation = np.array([1.0, 1.0, 1.0])
    again = plant.sense("probe")
    assert again["v"].tolist() == [1.0, 2.0, 3.0]
    assert not again["image"].any() and again["pose"].isIdentity()


# -- timelines -----------------------------------------------------------------------------
def test_steps_take_effect_at_their_time_and_hold_until_the_next(tmp_path: Path) -> None:
    plant = start(
        tmp_path,
        """
        seed: 5
        duration_s: 45
        devices:
          button:
            pressed:
              steps: [{t: 2.0, value: true}, {t: 2.2, value: false}, {t: 7, value: true}]
          probe:
            mode:
              initial: RUN
              steps: [{t: 0.5, value: FAULT}]
        """,
    )
    times = [0, 1999, 2000, 2199, 2200, 6999, 7000, 100_000]
    assert sampled(plant, "button", "pressed", times) == [
        False, False, True, True, False, False, True, True,
    ]  # fmt: skip
    assert plant.seed == 5 and plant.duration_ms() == 45_000
    other = start(
        tmp_path, "devices: {probe: {mode: {initial: RUN, steps: [{t: 0.5, value: FAULT}]}}}"
    )
    assert sampled(other, "probe", "mode", [0, 499, 500]) == ["RUN", "RUN", "FAULT"]


def test_constants_of_every_literal_type(tmp_path: Path) -> None:
    plant = start(
        tmp_path,
        """
        devices:
          probe:
            temp: {constant: 21.5}
            count: {constant: 7}
            mode: {constant: FAULT}
            v: {constant: [0.5, -1, 2]}
            pose: {constant: {xyz: [1, 2, 3], rpy_deg: [0, 0, 90]}}
        """,
    )
    probe = plant.sense("probe")
    assert (probe["temp"], probe["count"], probe["mode"]) == (21.5, 7, "FAULT")
    assert probe["v"].tolist() == [0.5, -1.0, 2.0]
    assert probe["pose"].translation.tolist() == [1.0, 2.0, 3.0]
    assert np.allclose(probe["pose"].rotation, pin.rpy.rpyToMatrix(0.0, 0.0, np.pi / 2))


def test_a_pulse_is_high_for_its_width_at_the_start_of_every_period(tmp_path: Path) -> None:
    plant = start(
        tmp_path,
        """
        devices:
          button: {pressed: {pulse: {period_s: 10, width_s: 0.2, start_s: 1.0}}}
          probe: {temp: {pulse: {period_s: 0.5, width_s: 0.1, high: 30.0, low: 20.0}}}
        """,
    )
    times = [0, 999, 1000, 1199, 1200, 10_999, 11_000, 11_199, 11_200]
    assert sampled(plant, "button", "pressed", times) == [
        False, False, True, True, False, False, True, True, False,
    ]  # fmt: skip
    other = start(tmp_path, "devices: {probe: {temp: {pulse: {period_s: 0.5, width_s: 0.1}}}}")
    assert sampled(other, "probe", "temp", [0, 99, 100, 499, 500, 600]) == [
        1.0, 1.0, 0.0, 0.0, 1.0, 0.0,
    ]  # fmt: skip


CSV = """\
t, temp, count,"mode",flag
0.0, 10.0, 1, IDLE, 0
1.0, 20.0, 2, RUN, true

3.0, 40.0, 3, "FAULT", 1
"""


CSV_SCENARIO = """
devices:
  probe:
    temp: {csv: {file: data/log.csv, interpolate: linear}}
    count: {csv: {file: data/log.csv}}
    mode: {csv: {file: data/log.csv, column: mode}}
  button: {pressed: {csv: {file: data/log.csv, column: flag}}}
  arm: {position: {initial: -1.0, csv: {file: late.csv, time: time, column: temp}}}
"""


@pytest.mark.parametrize(
    ("device", "ch", "times", "expected"),
    [
        (
            "probe",
            "temp",
            [0, 500, 1000, 2000, 2999, 3000, 9000],
            [10.0, 15.0, 20.0, 30.0, 39.99, 40.0, 40.0],
        ),
        ("probe", "count", [0, 999, 1000, 2999, 3000, 9000], [1, 1, 2, 2, 3, 3]),
        ("probe", "mode", [0, 999, 1000, 3000], ["IDLE", "IDLE", "RUN", "FAULT"]),
        ("button", "pressed", [0, 1000, 3000], [False, True, True]),
        ("arm", "position", [0, 1999, 2000, 3000, 4000, 5000], [-1.0, -1.0, 5.0, 5.0, 7.0, 7.0]),
    ],
)
def test_csv_timelines_hold_or_interpolate(
    tmp_path: Path, device: str, ch: str, times: list[int], expected: list[Any]
) -> None:
    """Rows relative to the scenario, quoted cells, blank lines, bool as 0/1/true; `initial`
    before the first row; linear between rows, the last row held after it."""
    write(tmp_path, CSV, "data/log.csv")
    write(tmp_path, "time,temp\n2,5.0\n4,7.0\n", "late.csv")
    values = sampled(start(tmp_path, CSV_SCENARIO), device, ch, times)
    if ch == "temp":
        assert values == pytest.approx(expected)
    else:
        assert values == expected
    assert [type(v) for v in values] == [type(e) for e in expected]


RANDOM = """
    seed: 11
    devices:
      probe:
        temp: {random: {min: 18.0, max: 22.0, every_s: 0.25}}
        count: {random: {min: -2, max: 2, every_s: 0.1}}
        mode: {random: {values: [RUN, FAULT], every_s: 0.5}}
      button: {pressed: {random: {p: 0.3, every_s: 0.02}}}
"""


def random_run(folder: Path, seed: int | None, times: list[int]) -> dict[str, list[Any]]:
    plant = start(folder, RANDOM, seed=seed)
    out: dict[str, list[Any]] = {"temp": [], "count": [], "mode": [], "pressed": []}
    for t in times:
        plant.advance(t - plant.now_ms)
        probe, button = plant.sense("probe"), plant.sense("button")
        for ch in ("temp", "count", "mode"):
            out[ch].append(probe[ch])
        out["pressed"].append(button["pressed"])
    return out


def test_random_values_are_in_range_and_new_every_interval(tmp_path: Path) -> None:
    values = random_run(tmp_path, None, list(range(0, 20_000, 10)))
    temp = values["temp"]
    assert all(18.0 <= x <= 22.0 for x in temp) and all(type(x) is float for x in temp)
    assert all(temp[i] == temp[i - i % 25] for i in range(len(temp)))  # 250 ms intervals
    assert len(set(temp)) == 80
    assert set(values["count"]) == {-2, -1, 0, 1, 2}
    assert set(values["mode"]) == {"RUN", "FAULT"}
    share = sum(values["pressed"]) / len(values["pressed"])
    assert 0.25 < share < 0.35 and all(type(x) is bool for x in values["pressed"])


def test_random_values_depend_on_the_seed_only(tmp_path: Path) -> None:
    every_ms = list(range(0, 5000))
    sparse = list(range(0, 5000, 250))
    dense = random_run(tmp_path, None, every_ms)
    assert random_run(tmp_path, None, every_ms) == dense
    assert random_run(tmp_path, 11, every_ms) == dense  # the scenario's seed is 11
    few = random_run(tmp_path, None, sparse)
    assert few == {ch: [v[t] for t in sparse] for ch, v in dense.items()}
    other = random_run(tmp_path, 12, every_ms)
    assert other["temp"] != dense["temp"] and other["pressed"] != dense["pressed"]
    assert start(tmp_path, RANDOM, seed=12).seed == 12 and start(tmp_path, RANDOM).seed == 11


def test_a_channel_keeps_its_random_values_when_another_is_scripted(tmp_path: Path) -> None:
    alone = start(tmp_path, "devices: {probe: {temp: {random: {min: 0, max: 1, every_s: 1}}}}")
    values = sampled(alone, "probe", "temp", list(range(0, 10_000, 1000)))
    both = start(
        tmp_path,
        """
        devices:
          button: {pressed: {random: {p: 0.5, every_s: 0.001}}}
          probe: {temp: {random: {min: 0, max: 1, every_s: 1}}}
        """,
    )
    assert sampled(both, "probe", "temp", list(range(0, 10_000, 1000))) == values


# -- the recorded effectors ------------------------------------------------------------------
def test_effector_commands_are_recorded_as_changes(tmp_path: Path) -> None:
    plant = start(tmp_path, "duration_s: 2.5\ndevices: {}\n")
    for step in range(6):
        plant.actuate("lamps", {"red": step >= 3, "green": step < 3})
        if step % 2 == 0:
            plant.actuate("arm", {"target": np.array([0.1 * step, 0.0])})
        plant.advance(50)
    summary = plant.summary()
    assert summary == {
        "seed": 0,
        "effectors": {
            "lamps": {"red": [[0.0, False], [0.15, True]], "green": [[0.0, True], [0.15, False]]},
            "arm": {"target": [[0.0, [0.0, 0.0]], [0.1, [0.2, 0.0]], [0.2, [0.4, 0.0]]]},
        },
        "commands": {"lamps": 6, "arm": 3},
    }
    assert json.loads(json.dumps(summary)) == summary
    assert plant.progress_text() == "9 commands recorded"
    assert plant.duration_ms() == 2500


def test_an_effector_never_commanded_has_empty_timelines() -> None:
    plant = start(None)
    assert plant.summary()["effectors"] == {
        "lamps": {"red": [], "green": []},
        "arm": {"target": []},
    }
    assert plant.summary()["commands"] == {"lamps": 0, "arm": 0}
    plant.actuate("lamps", {"red": True, "green": False})
    assert plant.progress_text() == "1 command recorded"


# -- bad scenarios ---------------------------------------------------------------------------
BAD = [
    (
        "unknown device",
        "devices:\n  buton:\n    pressed: {constant: true}\n",
        None,
        [("s.yaml:2:3", "the spec has no device 'buton'", "did you mean 'button'?")],
    ),
    (
        "unknown channel",
        "devices:\n  button:\n    presed: {constant: true}\n",
        None,
        [
            (
                "s.yaml:3:5",
                "device 'button' has no output channel 'presed'",
                "did you mean 'pressed'?",
            )
        ],
    ),
    (
        "effector input",
        "devices:\n  lamps:\n    red: {constant: true}\n",
        None,
        [
            (
                "s.yaml:3:5",
                "'red' is an input of the real effector 'lamps': effector inputs are recorded, "
                "not scripted",
                "'lamps' has no output channels to script",
            )
        ],
    ),
    (
        "two timeline kinds",
        "devices:\n  button:\n    pressed: {constant: true, steps: []}\n",
        None,
        [
            (
                "s.yaml:3:31",
                "button.pressed has two timelines, 'constant' and 'steps': give one",
                None,
            )
        ],
    ),
    (
        "no timeline",
        "devices:\n  button:\n    pressed: {initial: true}\n",
        None,
        [
            (
                "s.yaml:3:5",
                "button.pressed has no timeline",
                "give one of steps, constant, pulse, csv, random",
            )
        ],
    ),
    (
        "wrong enum value",
        "devices:\n  probe:\n    mode: {constant: STOP}\n",
        None,
        [
            (
                "s.yaml:3:22",
                "expected one of IDLE, RUN, FAULT, got 'STOP' "
                "(probe.mode is enum{IDLE, RUN, FAULT})",
                None,
            )
        ],
    ),
    (
        "bool for a float",
        "devices:\n  probe:\n    temp: {constant: true}\n",
        None,
        [("s.yaml:3:22", "expected a finite number, got True (probe.temp is float [degC])", None)],
    ),
    (
        "float for an int",
        "devices:\n  probe:\n    count: {steps: [{t: 1, value: 2.5}]}\n",
        None,
        [("s.yaml:3:35", "expected an integer, got 2.5 (probe.count is int)", None)],
    ),
    (
        "vector of the wrong size",
        "devices:\n  probe:\n    v: {constant: [1, 2]}\n",
        None,
        [("s.yaml:3:19", "vector must be a list of 3 numbers (probe.v is vector[3] [m])", None)],
    ),
    (
        "steps not increasing",
        "devices:\n  button:\n    pressed:\n      steps:\n        - {t: 2, value: true}\n"
        "        - {t: 2, value: false}\n",
        None,
        [("s.yaml:6:15", "step times must increase strictly: 2.0 after 2.0", None)],
    ),
    (
        "negative time",
        "devices:\n  button:\n    pressed:\n      steps: [{t: -0.5, value: true}]\n",
        None,
        [("s.yaml:4:19", "t: must be at least 0.0, not -0.5", None)],
    ),
    (
        "missing CSV",
        "devices:\n  probe:\n    temp: {csv: {file: nowhere.csv}}\n",
        None,
        [("s.yaml:3:24", "CSV file not found: {dir}/nowhere.csv", None)],
    ),
    (
        "CSV without the column",
        "devices:\n  probe:\n    temp: {csv: {file: data.csv, column: tmp}}\n",
        "t,temp\n0,1.5\n",
        [("s.yaml:3:42", "CSV file {dir}/data.csv has no column 'tmp'", "did you mean 'temp'?")],
    ),
    (
        "CSV bad cell",
        "devices:\n  probe:\n    temp: {csv: {file: data.csv}}\n",
        "t,temp\n0,1.5\n1, warm\n",
        [
            (
                "data.csv:3:4",
                "column 'temp': 'warm' is not a finite number (probe.temp is float [degC])",
                None,
            )
        ],
    ),
    (
        "CSV times not increasing",
        "devices:\n  button:\n    pressed: {csv: {file: data.csv, column: p}}\n",
        "t,p\n0,1\n2,0\n1.5,1\n",
        [("data.csv:4:1", "times must increase strictly: 1.5 after 2.0", None)],
    ),
    (
        "linear on an int",
        "devices:\n  probe:\n    count: {csv: {file: data.csv, interpolate: linear}}\n",
        "t,count\n0,1\n",
        [
            (
                "s.yaml:3:48",
                "linear interpolation is for float channels; probe.count is int",
                None,
            )
        ],
    ),
    (
        "pulse width not below its period",
        "devices:\n  button:\n    pressed: {pulse: {period_s: 1, width_s: 1.5}}\n",
        None,
        [("s.yaml:3:45", "width_s 1.5 must be less than period_s 1.0", None)],
    ),
    (
        "random min above max",
        "devices:\n  probe:\n    temp: {random: {min: 22, max: 18, every_s: 1}}\n",
        None,
        [("s.yaml:3:26", "min 22.0 is greater than max 18.0", None)],
    ),
    (
        "random too often",
        "devices:\n  probe:\n    temp: {random: {min: 0, max: 1, every_s: 0.0001}}\n",
        None,
        [("s.yaml:3:46", "every_s: must be at least 0.001, not 0.0001", None)],
    ),
    (
        "a bare value",
        "devices:\n  button:\n    pressed: true\n",
        None,
        [
            (
                "s.yaml:3:14",
                "the timeline of button.pressed: expected a mapping with one of steps, constant, "
                "pulse, csv, random",
                "e.g. {constant: true}",
            )
        ],
    ),
    (
        "initial with a constant",
        "devices:\n  probe:\n    temp: {constant: 1.0, initial: 0.0}\n",
        None,
        [
            (
                "s.yaml:3:27",
                "'initial' is the value before the first step or row; a constant timeline has none",
                None,
            )
        ],
    ),
    (
        "random for a vector",
        "devices:\n  probe:\n    v: {random: {min: 0, max: 1, every_s: 1}}\n",
        None,
        [
            (
                "s.yaml:3:17",
                "a random timeline gives float, int, bool, enum, not vector[3] [m]",
                None,
            )
        ],
    ),
    (
        "random bool with min",
        "devices:\n  button:\n    pressed: {random: {min: 0, every_s: 1}}\n",
        None,
        [("s.yaml:3:24", "random bool takes p, not 'min'", None)],
    ),
    (
        "CSV row too short",
        "devices:\n  probe:\n    temp: {csv: {file: data.csv}}\n",
        "t,temp\n0,1.5\n1\n",
        [("data.csv:3:1", "row has 1 cell; the header has 2", None)],
    ),
    (
        "unknown key",
        "devices:\n  button:\n    pressed: {stpes: []}\n",
        None,
        [("s.yaml:3:15", "unknown key 'stpes'", "did you mean 'steps'?")],
    ),
    (
        "unknown top-level key and a bad device together",
        "sed: 3\ndevices:\n  probe: {image: {constant: 0}}\n",
        None,
        [
            ("s.yaml:1:1", "unknown key 'sed'", "did you mean 'seed'?"),
            (
                "s.yaml:3:11",
                "image channel probe.image is not scripted: it gives a black image of its shape",
                "remove it from the scenario",
            ),
        ],
    ),
]


@pytest.mark.parametrize(("text", "csv", "expected"), [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_a_bad_scenario_is_located(
    tmp_path: Path, text: str, csv: str | None, expected: list[tuple[str, str, str | None]]
) -> None:
    scenario = write(tmp_path, text)
    if csv is not None:
        (tmp_path / "data.csv").write_text(csv)
    problems = ScriptedPlant.check(PlantRequest(devices=DEVICES, scenario=scenario))
    assert all(isinstance(p, Diagnostic) for p in problems)
    found = [
        (f"{Path(p.location.file).name}:{p.location.line}:{p.location.col}", p.message, p.hint)
        for p in problems
    ]
    where = str(tmp_path.resolve())
    assert found == [(at, message.replace("{dir}", where), hint) for at, message, hint in expected]
    with pytest.raises(Exception) as raised:
        ScriptedPlant(PlantRequest(devices=DEVICES, scenario=scenario))
    assert [d.message for d in raised.value.diagnostics] == [m for _, m, _ in found]


def test_a_missing_scenario_file_is_a_diagnostic(tmp_path: Path) -> None:
    problems = ScriptedPlant.check(PlantRequest(devices=DEVICES, scenario=tmp_path / "no.yaml"))
    assert [p.message for p in problems] == ["scenario file not found"]


# -- properties ------------------------------------------------------------------------------
step_lists = st.lists(
    st.tuples(st.integers(0, 20_000), st.integers(-1000, 1000)),
    max_size=30,
    unique_by=lambda s: s[0],
).map(sorted)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(steps=step_lists, initial=st.integers(-5, 5), probes=st.lists(st.integers(0, 21_000)))
def test_a_step_timeline_gives_the_last_step_at_or_before_now(
    tmp_path_factory: pytest.TempPathFactory,
    steps: list[tuple[int, int]],
    initial: int,
    probes: list[int],
) -> None:
    folder = tmp_path_factory.mktemp("steps")
    timeline = {"initial": initial, "steps": [{"t": ms / 1000, "value": v} for ms, v in steps]}
    plant = start(folder, json.dumps({"devices": {"probe": {"count": timeline}}}))
    times = sorted(set(probes) | {ms for ms, _ in steps} | {ms - 1 for ms, _ in steps if ms})
    for t, value in zip(times, sampled(plant, "probe", "count", times), strict=True):
        before = [v for ms, v in steps if ms <= t]
        assert value == (before[-1] if before else initial)


yaml_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-3, 3)
    | st.floats(-1e3, 1e3)
    | st.sampled_from(["RUN", "x", "data.csv", "steps", "t"]),
    lambda inner: (
        st.lists(inner, max_size=3)
        | st.dictionaries(
            st.sampled_from(
                [
                    "t",
                    "value",
                    "steps",
                    "csv",
                    "file",
                    "min",
                    "max",
                    "p",
                    "every_s",
                    "pulse",
                    "period_s",
                    "width_s",
                    "constant",
                    "random",
                    "initial",
                ]
            ),
            inner,
            max_size=4,
        )
    ),
    max_leaves=12,
)
scenarios = st.fixed_dictionaries(
    {},
    optional={
        "seed": yaml_values,
        "devices": st.dictionaries(
            st.sampled_from(["button", "probe", "lamps", "arm", "nobody"]),
            st.dictionaries(
                st.sampled_from(["pressed", "temp", "count", "mode", "v", "pose", "red", "x"]),
                yaml_values,
                max_size=3,
            ),
            max_size=3,
        ),
    },
)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=scenarios)
def test_check_never_raises_and_a_checked_scenario_runs(
    tmp_path_factory: pytest.TempPathFactory, data: dict[str, Any]
) -> None:
    folder = tmp_path_factory.mktemp("fuzz")
    (folder / "data.csv").write_text("t,temp,count\n0,1.5,1\n1,2.5,x\n")
    scenario = write(folder, json.dumps(data))
    request = PlantRequest(devices=DEVICES, scenario=scenario)
    problems = ScriptedPlant.check(request)
    assert all(isinstance(p, Diagnostic) and p.location.line >= 1 for p in problems)
    if not problems:
        plant = ScriptedPlant(request)
        for _ in range(3):
            for name in DEVICES:
                plant.sense(name)
            plant.advance(700)
