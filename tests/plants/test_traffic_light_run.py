"""The traffic-light example run as a user runs it, on the scripted plant of its spec.

`redcube run specs/examples/traffic_light.yaml --report` presses the button as the scenario
says and records the lamp head L1; from the report's lamp timelines these tests check the
crossing's safety at every instant and that every press is served in the time the spec
implies.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import SPECS

SPEC = SPECS / "examples" / "traffic_light.yaml"
LAMPS = ("red", "amber", "green")

Timeline = list[list[Any]]
"""A recorded channel: `[[t_s, value], ...]`, one entry per change."""


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    path = tmp_path_factory.mktemp("run") / "report.json"
    result = CliRunner().invoke(app, ["run", str(SPEC), "--report", str(path), "--quiet"])
    assert result.exit_code == 0, result.output
    return json.loads(path.read_text())


@pytest.fixture(scope="module")
def spec() -> dict[str, Any]:
    return yaml.safe_load(SPEC.read_text())


def presses_s(spec: dict[str, Any]) -> list[float]:
    """When the scenario closes the button's contact (its steps to true)."""
    scenario = SPEC.parent / spec["plant"]["scenario"]
    steps = yaml.safe_load(scenario.read_text())["devices"]["B1"]["pressed"]["steps"]
    return [s["t"] for s in steps if s["value"]]


def service_time_s(spec: dict[str, Any]) -> float:
    """The longest a press may wait for the traffic's red, from the spec's own numbers.

    The worst press comes just as a green begins: the controller keeps the green for
    green_min of its steps, then shows amber for amber_steps, then red. On top of that:
    one controller step for the step on which the phase changes, plus one period of the
    button (the press is sampled) and one of the lamps (the new phase is lit).
    """
    subsystems = spec["agents"]["crossing"]["subsystems"]
    controller = subsystems["controller"]
    step_s = controller["period_ms"] / 1000
    green_min = controller["memory"]["green_min"]["init"]
    cycle = controller["behaviours"]["Cycle"]["transitions"][0]["blocks"][0]
    assert cycle["call"].endswith(":advance_phase")
    amber = cycle["params"]["amber_steps"]
    margin_s = (
        step_s + (subsystems["button"]["period_ms"] + subsystems["lamps"]["period_ms"]) / 1000
    )
    return (green_min + amber) * step_s + margin_s


def lamp_states(effectors: dict[str, dict[str, Timeline]]) -> list[tuple[float, dict[str, bool]]]:
    """The lamp head's state from each change of any lamp on, in time order."""
    timelines = {lamp: effectors["L1"][lamp] for lamp in LAMPS}
    times = sorted({t for timeline in timelines.values() for t, _ in timeline})
    return [(t, {lamp: value_at(timelines[lamp], t) for lamp in LAMPS}) for t in times]


def value_at(timeline: Timeline, t: float) -> bool:
    before = [value for at, value in timeline if at <= t]
    assert before, f"no command at or before {t} s"
    return before[-1]


def test_the_run_records_the_lamp_head_from_the_start(report: dict[str, Any]) -> None:
    plant = report["plant"]
    assert report["outcome"] == "duration" and report["sim_time_s"] == 60.0  # duration_s
    assert set(plant["effectors"]) == {"L1"} and plant["commands"]["L1"] > 0
    for lamp in LAMPS:
        timeline = plant["effectors"]["L1"][lamp]
        assert timeline[0][0] == 0.0  # commanded from the first tick: no instant unchecked
        assert all(a[1] != b[1] for a, b in zip(timeline, timeline[1:], strict=False))


def test_never_green_with_red_or_amber_and_never_dark(report: dict[str, Any]) -> None:
    states = lamp_states(report["plant"]["effectors"])
    assert len(states) > 10  # the scenario runs several cycles
    for t, lit in states:
        assert not (lit["green"] and (lit["red"] or lit["amber"])), f"at {t} s: {lit}"
        assert any(lit.values()), f"all dark at {t} s"


def test_every_press_is_served_in_time(report: dict[str, Any], spec: dict[str, Any]) -> None:
    red = report["plant"]["effectors"]["L1"]["red"]
    limit = service_time_s(spec)
    assert limit == pytest.approx(8.17)  # (50 + 30) * 0.1 s + 0.1 + 0.02 + 0.05 s
    presses = presses_s(spec)
    assert len(presses) == 4
    for press in presses:
        lit_at_press = value_at(red, press)
        lit_later = [t for t, on in red if on and press < t <= press + limit]
        assert lit_at_press or lit_later, f"the press at {press} s waited more than {limit} s"


def test_a_press_in_the_minimum_green_waits_for_it(
    report: dict[str, Any], spec: dict[str, Any]
) -> None:
    """The first press comes within the minimum green: amber only once it has passed."""
    controller = spec["agents"]["crossing"]["subsystems"]["controller"]
    green_min_s = controller["memory"]["green_min"]["init"] * controller["period_ms"] / 1000
    first = presses_s(spec)[0]
    assert first < green_min_s
    amber_on = [t for t, on in report["plant"]["effectors"]["L1"]["amber"] if on]
    assert green_min_s <= amber_on[0] < green_min_s + 0.2


def test_the_run_is_the_same_every_time(report: dict[str, Any], tmp_path: Path) -> None:
    path = tmp_path / "again.json"
    result = CliRunner().invoke(app, ["run", str(SPEC), "--report", str(path), "--quiet"])
    assert result.exit_code == 0, result.output
    assert json.loads(path.read_text())["plant"] == report["plant"]
