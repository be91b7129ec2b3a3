"""What a step is charged, and what observers and the plant see of a run: the view after
each tick's commit, observers called outside the steps' timing, the plant's hooks."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from redcube.plants import Plant, PlantRequest
from redcube.runtime.engine import STEP_CLOCK, Interpreter
from redcube.runtime.observe import Observer, RunView
from redcube.spec.load import check_spec

SPEC = """
redcube: 1
name: watched
plant: {model: watched_plant:Source}
devices:
  S1:
    kind: real_receptor
    period_ms: 20
    outputs: {v: {type: int}}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory: {n: {type: int, init: 0}}
        inputs: {x: {from: r.y}}
        behaviours:
          Wait:
            initial: not new(x)
            terminal: true
          Count:
            initial: new(x)
            terminal: true
            transitions:
              - target: memory
                blocks: [{call: "watched_blocks:nap", in: {value: x.v}}]
                set: {n: next}
      r:
        kind: virtual_receptor
        period_ms: 20
        inputs: {x: {from: S1}}
        outputs: {y: {to: c.x, fields: {v: {type: int}}}}
        behaviours:
          Pass:
            initial: true
            terminal: false
            transitions: [{target: y, set: {v: x.v}}]
"""

BLOCKS = """
import time

from redcube.blocks import transition_block

NAP_S = 0.0


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def nap(value):
    time.sleep(NAP_S)
    return {"next": value + 1}
"""

PLANT = """
from redcube.plants import Plant, channel, receptor


class Source(Plant):
    devices = {"S1": receptor({"v": channel("int")})}

    def __init__(self, request):
        super().__init__(request)
        self.t_ms, self.views = 0, []

    def observe(self, view):
        self.views.append(view)

    def sense(self, device):
        return {"v": self.t_ms}

    def advance(self, ms):
        self.t_ms += ms
"""


@pytest.fixture
def system(tmp_path: Path):
    (tmp_path / "watched_blocks.py").write_text(BLOCKS)
    (tmp_path / "watched_plant.py").write_text(PLANT)
    (tmp_path / "spec.yaml").write_text(SPEC)
    result = check_spec(tmp_path / "spec.yaml", load_code=True)
    assert result.ok, result.diagnostics
    return result.system


class Recording(Observer):
    name = "the test's observer"

    def __init__(self, busy_s: float = 0.0, fail_at: int | None = None) -> None:
        self.events: list[tuple] = []
        self.busy_s, self.fail_at = busy_s, fail_at

    def start(self, view: RunView) -> None:
        self.events.append(("start", view.t_ms))

    def tick(self, view: RunView) -> None:
        if view.t_ms == self.fail_at:
            raise OSError("disk full")
        end = time.thread_time() + self.busy_s
        while time.thread_time() < end:  # an expensive frame
            pass
        written = view.written("r", "y")
        self.events.append(
            (
                view.t_ms,
                view.behaviour("c"),
                view.stepped("c"),
                view.stepped("r"),
                dict(view.memory("c")),
                None if written is None else (written.t_ms, dict(written.values)),
                view.sensed("S1"),
            )
        )

    def close(self) -> None:
        self.events.append(("close",))


def test_the_view_after_each_tick(system) -> None:
    plant = system.plant.cls(PlantRequest())
    observer = Recording()
    interp = Interpreter(system, plant=plant, observers=[observer])
    assert interp.run(40).reason == "duration"
    assert plant.views == [interp.view]  # the plant was handed the view, once
    assert observer.events[0] == ("start", -10)
    ticks = observer.events[1:]
    assert [e[0] for e in ticks] == [0, 10, 20, 30]
    # t = 0: r passes S1's first reading on; c (which reads it at the next step) waits
    assert ticks[0][1:] == ("Wait", True, True, {"n": 0}, (0, {"v": 0}), {"v": 0})
    # t = 10: c counts what r wrote at 0; r did not step, S1 was not sensed
    assert ticks[1][1:] == ("Count", True, False, {"n": 1}, (0, {"v": 0}), None)
    assert ticks[2][1:] == ("Wait", True, True, {"n": 1}, (20, {"v": 20}), {"v": 20})
    assert ticks[3][1:5] == ("Count", True, False, {"n": 21})


def test_the_view_cannot_change_the_run(system) -> None:
    interp = Interpreter(system, plant=system.plant.cls(PlantRequest()))
    interp.run(20)
    with pytest.raises(TypeError):
        interp.view.memory("c")["n"] = 5  # type: ignore[index]


def test_an_observer_that_fails_stops_the_run_with_one_message(system) -> None:
    interp = Interpreter(
        system, plant=system.plant.cls(PlantRequest()), observers=[Recording(fail_at=20)]
    )
    outcome = interp.run(100)
    assert outcome.reason == "error" and outcome.t_ms == 20
    assert outcome.message == "t = 0.020 s: the test's observer failed: OSError: disk full"


def test_a_step_is_charged_its_cpu_time_not_the_observers_nor_waiting(system) -> None:
    import watched_blocks  # the module beside the spec, imported by check_spec

    watched_blocks.NAP_S = 0.015  # longer than c's 10 ms period, but no CPU
    try:
        interp = Interpreter(
            system, plant=system.plant.cls(PlantRequest()), observers=[Recording(busy_s=0.02)]
        )
        wall = time.perf_counter()
        interp.run(200)
        wall = time.perf_counter() - wall
    finally:
        watched_blocks.NAP_S = 0.0
    timing = interp.timing()["c"]
    assert wall > 20 * 0.02  # the observers and the naps did take their time
    assert timing["overruns"] == 0, timing
    assert timing["compute_ms"]["max"] < 5.0
    assert STEP_CLOCK is time.thread_time_ns


def test_the_base_plant_ignores_the_view_and_has_no_bodies() -> None:
    class Bare(Plant):
        pass

    plant = Bare(PlantRequest())
    assert plant.observe(RunView({}, 1)) is None
    assert plant.bodies() == {}
