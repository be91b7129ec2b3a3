"""The execution semantics of docs/semantics.md, case by case."""

from __future__ import annotations

import pytest

from redcube.errors import RunError
from redcube.runtime.engine import Interpreter
from redcube.spec.load import check_spec
from tests.runtime.helpers import load, run_trace, steps_of, write_spec

TWO_RATES = """
redcube: 1
name: two_rates
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: {c_period}
        memory:
          seen: {{type: int, init: 0}}
        inputs:
          x: {{from: r.y}}
        behaviours:
          Wait:
            initial: not new(x)
            terminal: true
          Take:
            initial: new(x)
            terminal: true
            transitions:
              - target: memory
                set: {{seen: x.count}}
      r:
        kind: virtual_receptor
        period_ms: {r_period}
        memory:
          count: {{type: int, init: 0}}
        outputs:
          y:
            to: c.x
            fields:
              count: {{type: int}}
        behaviours:
          Tick:
            initial: true
            terminal: false
            transitions:
              - target: y
                blocks:
                  - call: blocks_for_tests:increment
                    in: {{value: count}}
                set: {{count: next}}
              - target: memory
                set: {{count: next}}
"""


def two_rates(tmp_path, c_period=10, r_period=10):
    return write_spec(tmp_path, TWO_RATES.format(c_period=c_period, r_period=r_period))


def test_first_steps_at_time_zero_and_simultaneous_reads_see_the_old_values(tmp_path):
    records, _ = run_trace(two_rates(tmp_path), 30)
    c = steps_of(records, "c")
    assert [r["t_ms"] for r in c] == [0, 10, 20]
    # At t=0 r writes, but c reads the pre-tick state: nothing new yet.
    assert c[0]["behaviour"] == "Wait"
    # At t=10 c sees r's write of t=0 (count 1), not the one r makes at t=10.
    assert c[1]["behaviour"] == "Take" and c[1]["memory"] == {"seen": 1}
    assert c[2]["memory"] == {"seen": 2}


def test_freshness_is_consumed_by_reading_and_not_by_testing(tmp_path):
    # c every 10 ms, r every 30 ms: c reads each write once, then waits twice.
    records, _ = run_trace(two_rates(tmp_path, 10, 30), 100)
    c = [r["behaviour"] for r in steps_of(records, "c")]
    assert c == ["Wait", "Take", "Wait", "Wait", "Take", "Wait", "Wait", "Take", "Wait", "Wait"]
    takes = [r for r in steps_of(records, "c") if r["behaviour"] == "Take"]
    assert all(r["consumed"] == ["x"] for r in takes)
    assert all("consumed" not in r for r in steps_of(records, "c") if r["behaviour"] == "Wait")


def test_base_step_is_the_gcd_of_periods(tmp_path):
    system = load(two_rates(tmp_path, 10, 4))
    assert system.base_step_ms == 2
    interp = Interpreter(system)
    interp.run(40)
    assert interp.timing()["c"]["steps"] == 4
    assert interp.timing()["r"]["steps"] == 10


HOLD = """
redcube: 1
name: hold
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 1
        memory:
          n: {type: int, init: 0}
          phase: {type: enum, values: [A, B], init: A}
        behaviours:
          InA:
            initial: phase == A
            terminal: phase == B
            transitions:
              - target: memory
                when: steps >= 3
                set: {phase: {value: B}}
          InB:
            initial: phase == B
            terminal: steps >= 2
            transitions:
              - target: memory
                when: steps >= 2
                set: {phase: {value: A}}
"""


def test_terminal_condition_reads_the_next_memory_and_steps_counts_this_step(tmp_path):
    records, _ = run_trace(write_spec(tmp_path, HOLD), 20)
    runs = []
    for r in steps_of(records, "c"):
        if r["selected"]:
            runs.append([r["behaviour"], 0])
        runs[-1][1] += 1
    # InA lasts exactly 3 steps (ends in the step that sets B), InB exactly 2.
    assert runs[:6] == [["InA", 3], ["InB", 2], ["InA", 3], ["InB", 2], ["InA", 3], ["InB", 2]]
    ends = [r for r in steps_of(records, "c") if r["ended"]]
    assert all(e["steps"] == (3 if e["behaviour"] == "InA" else 2) for e in ends)


def test_reading_a_buffer_never_written_is_a_located_run_error(tmp_path):
    text = TWO_RATES.format(c_period=10, r_period=10).replace(
        "initial: not new(x)\n", "initial: x.count < 0\n"
    )
    text = text.replace("initial: new(x)\n", "initial: x.count >= 0\n")
    system = load(write_spec(tmp_path, text))
    outcome = Interpreter(system).run(20)
    assert outcome.reason == "error"
    where = system.subsystem("c").location  # the subsystem whose initial conditions read it
    assert where is not None and where.line > 0
    assert outcome.message.startswith(
        f"{where}: t = 0.000 s: a.c: an initial condition reads 'count', which was never "
        "written"
    ), outcome.message


def test_block_contract_violation_names_the_block(tmp_path):
    text = TWO_RATES.format(c_period=10, r_period=10).replace(
        "blocks_for_tests:increment", "blocks_for_tests:returns_float"
    )
    system = load(write_spec(tmp_path, text))
    outcome = Interpreter(system, check_contracts=True).run(20)
    assert outcome.reason == "error"
    assert "returns_float" in outcome.message and "expected int" in outcome.message


def test_no_initial_condition_holding_stops_with_the_atoms(tmp_path):
    text = HOLD.replace("initial: phase == B", "initial: phase == B and n > m")
    text = text.replace(
        "          n: {type: int, init: 0}\n",
        "          n: {type: int, init: 0}\n          m: {type: int, init: 5}\n",
    )
    # validate proves the gap (an error); the interpreter still guards against one at run
    # time, so run the system the checker built anyway.
    result = check_spec(write_spec(tmp_path, text), load_code=True)
    assert [d.message.split(":")[0] for d in result.errors] == [
        "initial conditions in c are not exhaustive"
    ]
    outcome = Interpreter(result.system).run(20)
    assert outcome.reason == "error"
    assert "no initial condition holds" in outcome.message
    assert (
        "phase = B" in outcome.message and "n = 0" in outcome.message and "m = 5" in outcome.message
    )


DEVICE = """
redcube: 1
name: device_no_plant
devices:
  S: {kind: real_receptor, period_ms: 10, outputs: {v: {type: int}}}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs: {x: {from: r.y}}
        behaviours:
          Only: {initial: true, terminal: false}
      r:
        kind: virtual_receptor
        period_ms: 10
        inputs: {z: {from: S}}
        outputs: {y: {to: c.x, fields: {v: {type: int}}}}
        behaviours:
          Pass:
            initial: true
            terminal: false
            transitions:
              - {target: y, set: {v: z.v}}
"""


def test_devices_without_a_plant_are_refused(tmp_path):
    system = load(write_spec(tmp_path, DEVICE))
    with pytest.raises(RunError, match="no plant"):
        Interpreter(system)
