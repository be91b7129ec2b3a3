"""How the interpreter drives a plant: one sense per device per period whatever the number
of readers, advance by the base step, finished asked before every tick, commands handed
over after the commit, and a plant's bad reading stopping the run."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.plants import Plant, PlantRequest, channel, effector, receptor
from redcube.runtime.engine import Interpreter
from redcube.spec.load import check_spec

SPEC = """
redcube: 1
name: two_readers
plant: {model: plant_for_contract:Counting}
devices:
  S1:
    kind: real_receptor
    period_ms: 20
    outputs: {v: {type: int}}
  M1:
    kind: real_effector
    period_ms: 10
    inputs: {u: {type: int}}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 20
        inputs: {x: {from: r1.y}, z: {from: r2.y}}
        behaviours:
          Run: {initial: true, terminal: false}
      r1:
        kind: virtual_receptor
        period_ms: 20
        inputs: {x: {from: S1}}
        outputs: {y: {to: c.x, fields: {v: {type: int}}}}
        behaviours:
          Pass:
            initial: true
            terminal: false
            transitions: [{target: y, set: {v: x.v}}]
      r2:
        kind: virtual_receptor
        period_ms: 20
        inputs: {x: {from: S1}}
        outputs: {y: {to: c.z, fields: {v: {type: int}}}}
        behaviours:
          Pass:
            initial: true
            terminal: false
            transitions: [{target: y, set: {v: x.v}}]
      e:
        kind: virtual_effector
        period_ms: 10
        outputs: {y: {to: M1}}
        memory: {n: {type: int, init: 0}}
        behaviours:
          Drive:
            initial: true
            terminal: false
            transitions:
              - {target: y, set: {u: n}}
              - target: memory
                blocks: [{call: "blocks_for_tests:increment", in: {value: n}}]
                set: {n: next}
"""

PLANT = """
from redcube.plants import Plant, channel, effector, receptor


class Counting(Plant):
    devices = {
        "S1": receptor({"v": channel("int")}),
        "M1": effector({"u": channel("int")}),
    }

    def __init__(self, request):
        super().__init__(request)
        self.t_ms, self.log = 0, []

    def sense(self, device):
        self.log.append(("sense", device, self.t_ms))
        return {"v": self.t_ms} if self.t_ms != 40 else {"v": "forty"}

    def actuate(self, device, values):
        self.log.append(("actuate", device, self.t_ms, values["u"]))

    def advance(self, ms):
        self.log.append(("advance", ms, self.t_ms))
        self.t_ms += ms
"""


@pytest.fixture
def system(tmp_path: Path):
    from helpers import HERE

    (tmp_path / "blocks_for_tests.py").write_text((HERE / "blocks_for_tests.py").read_text())
    (tmp_path / "plant_for_contract.py").write_text(PLANT)
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    result = check_spec(spec, load_code=True)
    assert result.ok, result.diagnostics
    return result.system


def test_a_device_is_sensed_once_per_period_and_the_plant_advances_by_the_base_step(
    system,
) -> None:
    plant = system.plant.cls(PlantRequest(devices={}))
    outcome = Interpreter(system, plant=plant).run(40)
    assert outcome.reason == "duration"
    senses = [e for e in plant.log if e[0] == "sense"]
    assert senses == [("sense", "S1", 0), ("sense", "S1", 20)]  # two readers, one reading
    advances = [e for e in plant.log if e[0] == "advance"]
    assert advances == [("advance", 10, t) for t in (0, 10, 20, 30)]  # base step 10 ms
    actuations = [e for e in plant.log if e[0] == "actuate"]
    assert actuations == [("actuate", "M1", t, n) for n, t in enumerate((0, 10, 20, 30))]
    # Within a tick: sense, then the commands of the tick's steps, then advance.
    first_tick = plant.log[:3]
    assert [e[0] for e in first_tick] == ["sense", "actuate", "advance"]


def test_a_reading_of_the_wrong_type_stops_the_run_naming_the_channel(system) -> None:
    plant = system.plant.cls(PlantRequest(devices={}))
    outcome = Interpreter(system, plant=plant).run(100)
    assert outcome.reason == "error" and outcome.t_ms == 40
    assert outcome.message == (
        f"{system.devices['S1'].location}: "  # the device whose channel it is
        "t = 0.040 s: plant 'Counting' gave device S1 channel 'v': expected int, got str"
    )
    assert system.devices["S1"].location.line > 0


class _Bare(Plant):
    devices = {"S1": receptor({"v": channel("int")}), "M1": effector({"u": channel("int")})}


def test_the_base_class_has_a_default_for_every_optional_method() -> None:
    plant = _Bare(PlantRequest(seed=7))
    plant.actuate("M1", {"u": 1})
    assert plant.finished is False and plant.duration_ms() is None
    assert plant.summary() == {} and plant.progress_text() == "" and plant.seed == 7
    with plant:
        pass
    with pytest.raises(NotImplementedError, match="does not implement sense"):
        plant.sense("S1")
    with pytest.raises(NotImplementedError, match="does not implement advance"):
        plant.advance(1)


def test_the_report_is_valid_json_whatever_the_summary_holds(tmp_path: Path) -> None:
    import json

    from redcube.runtime.session import RunOptions, run_system

    (tmp_path / "odd.py").write_text(
        PLANT.replace("class Counting", "class Odd")
        + "\n    def summary(self):\n"
        + "        return {'seen': {1, 2}, 'gain': float('nan'), 'when': __import__('datetime')}\n"
    )
    from helpers import HERE

    (tmp_path / "blocks_for_tests.py").write_text((HERE / "blocks_for_tests.py").read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC.replace("plant_for_contract:Counting", "odd:Odd"))
    report = tmp_path / "report.json"
    system = check_spec(spec, load_code=True).system
    run_system(system, RunOptions(duration_s=0.03, report=report))
    data = json.loads(report.read_text(), parse_constant=lambda c: pytest.fail(c))
    assert data["plant"]["seen"] == "{1, 2}" and data["plant"]["gain"] == "nan"
    assert data["plant"]["when"].startswith("<module 'datetime'")
