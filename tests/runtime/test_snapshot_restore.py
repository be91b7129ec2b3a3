"""Snapshot and restore of a run (redcube.api.start): run to t, snapshot, run on; restore,
run on again: the same trace, the same report, as a run that was never interrupted."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from redcube import api
from redcube.errors import SnapshotError
from redcube.runtime.engine import Interpreter
from redcube.runtime.observe import Observer

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "specs" / "examples"
HERE = Path(__file__).resolve().parent
NOISY = HERE / "snapshot_specs" / "noisy.yaml"
"""A scripted plant with a random sensor (its generator must be restored too) and a
recorded effector (what it recorded too), through a receptor, a control and an effector."""


def _records(path: Path) -> list[dict]:
    """The trace's tick records (steps and commands), without compute times."""
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        record = json.loads(line)
        if record["type"] in ("step", "actuate"):
            record.pop("compute_us", None)
            out.append(record)
    return out


def _comparable(report: dict) -> dict:
    """A report without what the wall clock measured."""
    report = json.loads(json.dumps(report))
    for key in ("wall_time_s", "real_time_factor"):
        report.pop(key)
    for stats in report["subsystems"].values():
        stats.pop("compute_ms")
        stats.pop("overruns")
    return report


def _straight(system, tmp_path: Path, until_s: float, **options) -> tuple[list[dict], dict]:
    trace = tmp_path / "straight.jsonl"
    with api.start(system, trace=trace, **options) as live:
        assert live.run_until(until_s).reason == "duration"
    return _records(trace), _comparable(live.close().report)


def _check_restore(system, tmp_path: Path, at_s: float, until_s: float, **options) -> None:
    straight, straight_report = _straight(system, tmp_path, until_s, **options)
    first, second = tmp_path / "first.jsonl", tmp_path / "second.jsonl"
    with api.start(system, trace=first, **options) as live:
        live.run_until(at_s)
        snapshot = live.snapshot()
        assert snapshot.t_ms == live.t_s * 1000
        assert live.run_until(until_s).reason == "duration"
        live.restore(snapshot, trace=second)
        assert live.t_s * 1000 == snapshot.t_ms
        assert live.run_until(until_s).reason == "duration"
        report = _comparable(live.close().report)
    at_ms = snapshot.t_ms
    before = [r for r in straight if r["t_ms"] < at_ms]
    after = [r for r in straight if r["t_ms"] >= at_ms]
    assert after, "the run went on after the snapshot"
    assert _records(first) == before + after  # the first leg is the straight run
    assert _records(second) == after  # and the restored run goes on as it did
    assert report == straight_report
    ends = [json.loads(line) for line in first.read_text().splitlines()][-1]
    assert ends["type"] == "end" and ends["reason"] == "restored"


@pytest.mark.parametrize("spec", ["counter.yaml", "token_ring.yaml"])
def test_a_run_without_a_plant_restored_goes_on_as_it_did(tmp_path, spec):
    system = api.load(EXAMPLES / spec)
    _check_restore(system, tmp_path, 1.23, 3.0)


def test_a_scripted_run_restored_goes_on_as_it_did(tmp_path):
    """The traffic light: the button's timeline and the recorded lamps."""
    system = api.load(EXAMPLES / "traffic_light.yaml")
    _check_restore(system, tmp_path, 21.9, 26.0)


def test_the_random_generators_are_restored(tmp_path):
    system = api.load(NOISY)
    _check_restore(system, tmp_path, 0.5, 1.5)
    _check_restore(system, tmp_path, 0.5, 1.5, seed=11)


def test_one_snapshot_restores_many_times():
    system = api.load(NOISY)
    with api.start(system) as live:
        live.run_until(0.4)
        snapshot = live.snapshot()
        ends = []
        for _ in range(3):
            live.run_until(1.0)
            ends.append({sub: dict(live.view.memory(sub)) for sub in live.view.subsystems})
            live.restore(snapshot)
    assert ends[0] == ends[1] == ends[2]
    assert ends[0]["c"]["last"] != 0.0


def test_the_snapshot_holds_the_whole_interpreter_state(tmp_path):
    """Memory, buffers, freshness, active behaviour and steps of every subsystem, the
    clock: restored into a second run of the same system, it goes on as the first."""
    system = api.load(EXAMPLES / "counter.yaml")
    one, two = Interpreter(system), Interpreter(system)
    one.run(1470)
    snapshot = one.snapshot()
    two.restore(snapshot)
    assert two.tick == one.tick
    for key, runner in one.runners.items():
        state, other = runner.state, two.runners[key].state
        assert state is not other
        assert (state.memory, state.fresh, state.active, state.steps) == (
            other.memory,
            other.fresh,
            other.active,
            other.steps,
        )
        assert {b: dict(v) for b, v in state.inputs.items()} == {
            b: dict(v) for b, v in other.inputs.items()
        }
    one.run(3000)
    two.run(3000)
    assert _memories(one) == _memories(two)
    # the snapshot was not changed by the runs after it
    assert snapshot.states["c"].memory != one.runners["c"].memory


def _memories(interp: Interpreter) -> dict:
    return {k: dict(r.memory) for k, r in interp.runners.items()}


def test_a_snapshot_of_another_system_is_refused():
    counter = api.load(EXAMPLES / "counter.yaml")
    other = api.load(EXAMPLES / "counter.yaml")
    snapshot = Interpreter(counter).snapshot()
    with pytest.raises(SnapshotError, match="another system"):
        Interpreter(other).restore(snapshot)


def test_a_plant_without_snapshot_says_so(tmp_path):
    """The thermostat's room (a plant of the spec's own) writes no snapshot(): the run's
    snapshot is a SnapshotError naming the plant, and the run goes on unharmed."""
    system = api.load(EXAMPLES / "thermostat.yaml")
    with api.start(system) as live:
        live.run_until(1.0)
        with pytest.raises(SnapshotError, match=r"plant \w+ cannot snapshot its world"):
            live.snapshot()
        assert live.run_until(2.0).reason == "duration"
    assert live.close().outcome.reason == "duration"


def test_the_conveyor_cell_says_it_cannot_snapshot():
    from redcube.plants.conveyor import ConveyorCellPlant

    assert not ConveyorCellPlant.supports_snapshot
    with pytest.raises(SnapshotError, match="cannot snapshot"):
        ConveyorCellPlant.snapshot(object.__new__(ConveyorCellPlant))


def test_a_watched_run_cannot_be_snapshot():
    system = api.load(EXAMPLES / "counter.yaml")

    class Film(Observer):
        name = "the film"

    interp = Interpreter(system, observers=[Film()])
    with pytest.raises(SnapshotError, match="the film"):
        interp.snapshot()


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(at_ms=st.integers(min_value=0, max_value=1400), seed=st.integers(0, 2**16))
def test_restore_at_any_step_gives_the_same_remaining_trace(tmp_path_factory, at_ms, seed):
    folder = tmp_path_factory.mktemp("restore")
    system = api.load(NOISY)
    _check_restore(system, folder, at_ms / 1000.0, 1.5, seed=seed)


FAILS_AT_FIVE = """
redcube: 1
name: fails_at_five
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        memory:
          n: {type: int, init: 0}
        behaviours:
          Go:
            initial: true
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: five_blocks:up_to_five
                    in: {value: n}
                set: {n: next}
"""

FIVE_BLOCKS = """
from redcube.blocks import transition_block


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def up_to_five(value):
    if value >= 5:
        raise ValueError("past five")
    return {"next": value + 1}
"""


def test_a_stopped_run_goes_no_further_until_a_snapshot_is_restored(tmp_path):
    (tmp_path / "spec.yaml").write_text(FAILS_AT_FIVE, encoding="utf-8")
    (tmp_path / "five_blocks.py").write_text(FIVE_BLOCKS, encoding="utf-8")
    system = api.load(tmp_path / "spec.yaml")
    with api.start(system) as live:
        live.run_until(0.3)
        snapshot = live.snapshot()
        stopped = live.run_until(2.0)
        assert stopped.reason == "error" and "past five" in stopped.message
        assert stopped.t_ms == 500
        assert live.run_until(3.0) is stopped  # no further
        assert live.view.memory("c")["n"] == 5
        live.restore(snapshot)
        assert live.view.memory("c")["n"] == 3
        assert live.run_until(0.5).reason == "duration"
        assert live.view.memory("c")["n"] == 5
    result = live.close()
    assert result.report["final_memory"]["c"] == {"n": 5}
    with pytest.raises(api.RunError, match="closed"):
        live.run_until(1.0)


def test_runs_of_one_system_share_its_compiled_form(tmp_path):
    """What a campaign's jobs of one variant do in one process: run the loaded system
    again; each run compiles nothing anew."""
    from redcube.runtime.compiled import compiled_system

    system = api.load(EXAMPLES / "counter.yaml")
    compiled = compiled_system(system)
    first = api.run(system, duration_s=1.0)
    with api.start(system) as live:
        assert all(live._interp.runners[k].compiled is compiled[k] for k in compiled)
    assert api.run(system, duration_s=1.0).report["final_memory"] == first.report["final_memory"]
