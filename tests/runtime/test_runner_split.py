"""The compiled form apart from a run's state: a pure step, an explicit commit, the
compiled form shared by every run of a system, the 'unwritten' marker, frozen block
parameters."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.runtime.compiled import (
    Unwritten,
    UnwrittenRead,
    commit,
    compiled_system,
    deliver,
    step,
)
from redcube.runtime.engine import Interpreter
from tests.runtime.helpers import load, write_spec

ROOT = Path(__file__).resolve().parents[2]
COUNTER = ROOT / "specs" / "examples" / "counter.yaml"


def _snapshot_of(state):
    return (dict(state.memory), dict(state.inputs), dict(state.fresh), state.active, state.steps)


def test_a_step_writes_no_state_and_the_commit_applies_it():
    system = load(COUNTER)
    interp = Interpreter(system)
    interp.run(1000)  # c has read counts, held, counted on: a state worth stepping
    runner = interp.runners["c"]
    compiled, state = runner.compiled, runner.state
    deliver(state, "x_t", {"count": 99})
    before = _snapshot_of(state)
    stats_before = (dict(runner.stats.selections), dict(runner.stats.behaviour_steps))
    result = step(compiled, state, 1.0)
    assert _snapshot_of(state) == before  # the step changed nothing
    assert (dict(runner.stats.selections), dict(runner.stats.behaviour_steps)) == stats_before
    again = step(compiled, state, 1.0)  # so stepping again gives the same result
    assert (again.behaviour, again.steps, again.memory, again.writes) == (
        result.behaviour,
        result.steps,
        result.memory,
        result.writes,
    )
    commit(state, result)
    assert state.steps == result.steps
    assert state.active == (None if result.ended else result.behaviour)
    assert all(not state.fresh[b] for b in result.consumed)
    if result.memory is not None:
        assert state.memory == result.memory


def test_the_compiled_form_is_built_once_and_runs_of_it_do_not_interfere():
    system = load(COUNTER)
    assert compiled_system(system) is compiled_system(system)
    first, second = Interpreter(system), Interpreter(system)
    for key in first.runners:
        assert first.runners[key].compiled is second.runners[key].compiled
        assert first.runners[key].state is not second.runners[key].state
    first.run(3000)
    untouched = {k: dict(r.memory) for k, r in second.runners.items()}
    assert untouched == {
        k: {n: f.init for n, f in r.sub.memory.items()} for k, r in second.runners.items()
    }
    second.run(3000)
    assert {k: dict(r.memory) for k, r in first.runners.items()} == {
        k: dict(r.memory) for k, r in second.runners.items()
    }
    assert {k: dict(r.selections) for k, r in first.runners.items()} == {
        k: dict(r.selections) for k, r in second.runners.items()
    }


def test_an_input_buffer_never_written_holds_the_unwritten_marker():
    system = load(COUNTER)
    state = compiled_system(system)["c"].initial_state()
    marker = state.inputs["x_t"]
    assert isinstance(marker, Unwritten) and marker.buffer == "x_t"
    assert len(marker) == 0 and marker.get("count", 7) == 7
    with pytest.raises(UnwrittenRead) as raised:
        marker["count"]
    assert not isinstance(raised.value, KeyError)
    assert (raised.value.buffer, raised.value.name) == ("x_t", "count")


ONE_BLOCK = """
redcube: 1
name: one_block
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          n: {{type: int, init: 0}}
        behaviours:
          Go:
            initial: true
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: {call}
                    in: {{value: n}}
                    params: {params}
                set: {{n: next}}
"""

BLOCKS = """
from redcube.blocks import transition_block


@transition_block(reads={"value": "int"}, writes={"next": "int"}, params=("gains",))
def grow_gains(value, gains):
    gains.append(1)
    return {"next": len(gains)}


@transition_block(reads={"value": "int"}, writes={"next": "int"}, params=("table",))
def write_table(value, table):
    table["k"] = value
    return {"next": len(table)}


@transition_block(reads={"value": "int"}, writes={"next": "int"}, params=("gains",))
def count_gains(value, gains):
    return {"next": value + len(gains)}


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def raises_key_error(value):
    return {}["missing"]
"""


def _one_block(tmp_path: Path, call: str, params: str):
    path = write_spec(tmp_path, ONE_BLOCK.format(call=call, params=params))
    (tmp_path / "param_blocks.py").write_text(BLOCKS, encoding="utf-8")
    return load(path)


@pytest.mark.parametrize(
    ("call", "params", "raised"),
    [
        ("param_blocks:grow_gains", "{gains: [1, 2]}", "AttributeError"),
        ("param_blocks:write_table", "{table: {a: 1}}", "TypeError"),
    ],
)
def test_a_block_changing_its_parameter_is_a_located_run_error(tmp_path, call, params, raised):
    system = _one_block(tmp_path, call, params)
    for _ in range(2):  # and the next run of the same system meets the same parameter
        outcome = Interpreter(system).run(50)
        assert outcome.reason == "error"
        assert outcome.t_ms == 0
        assert f"a.c.Go: block '{call.split(':')[1]}' ({call}) raised {raised}" in outcome.message
    block = system.subsystem("c").behaviours["Go"].transitions[0].blocks[0]
    assert block.params == ({"gains": [1, 2]} if "gains" in params else {"table": {"a": 1}})


def test_block_parameters_are_frozen_all_the_way_down(tmp_path):
    system = _one_block(tmp_path, "param_blocks:count_gains", "{gains: [[1, 2], {x: [3]}]}")
    (compiled,) = compiled_system(system).values()
    (block,) = compiled.behaviours[0].transitions[0].blocks
    gains = block.params["gains"]
    assert gains[0] == (1, 2) and isinstance(gains, tuple)
    assert gains[1]["x"] == (3,)
    with pytest.raises(TypeError):
        gains[1]["y"] = 1  # type: ignore[index]
    first = Interpreter(system)
    first.run(50)
    second = Interpreter(system)
    second.run(50)
    assert first.runners["c"].memory["n"] == second.runners["c"].memory["n"] == 10


def test_a_block_raising_key_error_is_its_own_error_not_an_unwritten_read(tmp_path):
    system = _one_block(tmp_path, "param_blocks:raises_key_error", "{}")
    outcome = Interpreter(system).run(50)
    assert outcome.reason == "error"
    assert "raised KeyError" in outcome.message
    assert "never written" not in outcome.message
