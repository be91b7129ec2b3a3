"""The traffic-light example: its blocks' logic, and the whole spec run against a button.

The example is the fully valid spec the export tests draw and describe; these tests keep
it an honest controller rather than a drawing.
"""

from __future__ import annotations

import itertools

import pytest

from redcube.agents.examples import traffic_light as tl
from redcube.plants import Plant
from redcube.runtime.engine import Interpreter


@pytest.mark.parametrize(("pressed", "was", "asks"), [
    (True, False, True), (True, True, False), (False, True, False), (False, False, False)])
def test_rising_edge(pressed: bool, was: bool, asks: bool) -> None:
    assert tl.rising_edge(pressed, was) == {"request": asks}


def test_count_up_holds_at_its_ceiling() -> None:
    assert tl.count_up(4) == {"next": 5}
    assert tl.count_up(9, ceiling=10) == {"next": 10}
    assert tl.count_up(10, ceiling=10) == {"next": 10}


def test_start_cycle() -> None:
    assert tl.start_cycle(True) == {"phase": "AMBER"}
    assert tl.start_cycle(False) == {"phase": "GREEN"}


def test_advance_phase_runs_the_cycle_with_its_durations() -> None:
    phase, elapsed, seen = "AMBER", 0, []
    for _ in range(3 + 5 + 2):
        seen.append(phase)
        out = tl.advance_phase(phase, elapsed, amber_steps=3, red_steps=5, red_amber_steps=2)
        phase, elapsed = out["next_phase"], out["next_elapsed"]
    assert seen == ["AMBER"] * 3 + ["RED"] * 5 + ["RED_AMBER"] * 2
    assert (phase, elapsed) == ("GREEN", 0)
    assert tl.advance_phase("GREEN", 7) == {"next_phase": "AMBER", "next_elapsed": 0}


def test_lamp_pattern() -> None:
    assert tl.lamp_pattern("RED_AMBER") == {"red": True, "amber": True, "green": False}
    assert tl.lamp_pattern("GREEN") == {"red": False, "amber": False, "green": True}
    assert tl.lamp_pattern("nonsense") == {"red": True, "amber": False, "green": False}


ALL_LAMPS = list(itertools.product([False, True], repeat=3))


@pytest.mark.parametrize(("red", "amber", "green"), ALL_LAMPS)
def test_interlock_never_shows_green_with_another_lamp_nor_nothing(red, amber, green) -> None:
    out = tl.interlock(red, amber, green)
    lit = (out["red_on"], out["amber_on"], out["green_on"])
    assert any(lit)
    assert not (out["green_on"] and (out["red_on"] or out["amber_on"]))
    if any((red, amber, green)) and not (green and (red or amber)):
        assert lit == (red, amber, green)


class Crossing(Plant):
    """A scripted plant: the button is held in the given intervals; the lamps are logged."""

    def __init__(self, presses_ms: list[tuple[int, int]]) -> None:
        self.t_ms, self.presses, self.lamps = 0, presses_ms, []

    def sense(self, device: str) -> dict[str, bool]:
        return {"pressed": any(a <= self.t_ms < b for a, b in self.presses)}

    def actuate(self, device: str, values: dict[str, bool]) -> None:
        lit = "+".join(k for k in ("red", "amber", "green") if values[k])
        if not self.lamps or self.lamps[-1][1] != lit:
            self.lamps.append((self.t_ms, lit))

    def advance(self, ms: int) -> None:
        self.t_ms += ms

    @property
    def finished(self) -> bool:
        return False


def test_a_press_gives_one_crossing_cycle(traffic) -> None:
    plant = Crossing([(6000, 6200)])
    outcome = Interpreter(traffic.system, plant=plant, check_contracts=True).run(20_000)
    assert outcome.reason == "duration", outcome.message
    shown = [lit for _, lit in plant.lamps]
    assert shown == ["green", "amber", "red", "red+amber", "green"]
    times = [t for t, _ in plant.lamps]
    assert 6000 < times[1] < 6300  # the request is seen within a few steps
    assert [b - a for a, b in itertools.pairwise(times[1:])] == [3000, 6000, 1000]


def test_a_press_during_the_minimum_green_waits_for_it(traffic) -> None:
    plant = Crossing([(1000, 1100)])
    Interpreter(traffic.system, plant=plant).run(8000)
    assert plant.lamps[0] == (0, "green")
    assert 5000 <= plant.lamps[1][0] < 5300 and plant.lamps[1][1] == "amber"
