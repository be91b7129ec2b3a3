"""Hypothesis properties of the interpreter on generated specs and on a1's control subsystem."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from redcube.runtime.compiled import SubsystemRunner
from redcube.runtime.engine import Interpreter
from redcube.runtime.trace import TraceWriter
from redcube.spec.load import check_spec
from tests.conftest import SPECS
from tests.runtime.helpers import load, run_trace, steps_of, without_timing, write_spec

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def small_specs(draw):
    """A control subsystem whose behaviours partition (new(x), mode), fed by a ticking receptor."""
    k = draw(st.integers(2, 3))
    modes = [f"M{i}" for i in range(k)]
    pc, pr = draw(st.sampled_from([1, 2, 3, 4])), draw(st.sampled_from([1, 2, 3, 5]))
    behaviours = []
    terminals = {}
    for mode in modes:
        for fresh in (True, False):
            name = f"{'Fresh' if fresh else 'Stale'}{mode}"
            kind = draw(st.sampled_from(["true", "steps", "leave"]))
            n = draw(st.integers(1, 4))
            terminal = {"true": "true", "steps": f"steps >= {n}", "leave": f"mode != {mode}"}[kind]
            terminals[name] = (kind, n, mode)
            order = draw(st.permutations(modes))
            source = "x.count" if fresh else "n"
            initial = f"{'' if fresh else 'not '}new(x) and mode == {mode}"
            behaviours.append(f"""
          {name}:
            initial: {initial}
            terminal: {terminal}
            transitions:
              - target: memory
                blocks:
                  - call: blocks_for_tests:pick_by_value
                    in: {{value: {source}}}
                    params: {{values: [{", ".join(order)}]}}
                  - call: blocks_for_tests:increment
                    in: {{value: n}}
                set: {{mode: choice, n: next}}""")
    control = f"""
      c:
        kind: control
        period_ms: {pc}
        memory:
          mode: {{type: enum, values: [{", ".join(modes)}], init: {modes[0]}}}
          n: {{type: int, init: 0}}
        inputs:
          x: {{from: r.y}}
        behaviours:{"".join(behaviours)}
"""
    receptor = f"""
      r:
        kind: virtual_receptor
        period_ms: {pr}
        memory:
          count: {{type: int, init: 0}}
        outputs:
          y: {{to: c.x, fields: {{count: {{type: int}}}}}}
        behaviours:
          Tick:
            initial: true
            terminal: false
            transitions:
              - target: y
                blocks:
                  - {{call: "blocks_for_tests:increment", in: {{value: count}}}}
                set: {{count: next}}
              - {{target: memory, set: {{count: next}}}}
"""
    head = "redcube: 1\nname: generated\nagents:\n  a:\n    subsystems:"
    swapped = draw(st.booleans())
    return (
        head + (receptor + control if swapped else control + receptor),
        head + (control + receptor if swapped else receptor + control),
        terminals,
    )


def _check_behaviour_loop(records: list[dict], terminals: dict) -> None:
    memory = {"mode": "M0", "n": 0}
    active = None
    for rec in records:
        if rec["selected"]:
            assert active is None, "a behaviour was selected while another was active"
            holding = [b for b, v in rec["conditions"].items() if v]
            assert holding == [rec["behaviour"]], (
                "selected without its initial condition holding alone"
            )
            active = rec["behaviour"]
        else:
            assert rec["behaviour"] == active, "the active behaviour changed without selection"
        if "memory" in rec:
            memory = rec["memory"]
        kind, n, mode = terminals[rec["behaviour"]]
        expected = {"true": True, "steps": rec["steps"] >= n, "leave": memory["mode"] != mode}[kind]
        assert rec["ended"] == expected, "ended other than when its terminal condition held"
        if kind == "true":
            assert rec["steps"] == 1 and rec["selected"], "a one-step behaviour lasted longer"
        if rec["ended"]:
            active = None


@SETTINGS
@given(small_specs())
def test_generated_specs_follow_the_behaviour_loop_and_ignore_listing_order(case):
    text, reordered, terminals = case
    with tempfile.TemporaryDirectory() as tmp:
        records, _ = run_trace(write_spec(Path(tmp), text), 60)
        again, _ = run_trace(write_spec(Path(tmp), reordered, "reordered.yaml"), 60)
        rerun, _ = run_trace(write_spec(Path(tmp), text, "rerun.yaml"), 60)
    _check_behaviour_loop(steps_of(records, "c"), terminals)
    strip = lambda rs: without_timing(r for r in rs if r["type"] != "header")  # noqa: E731
    assert strip(records) == strip(again)
    assert strip(records) == strip(rerun)


# -- a1's control subsystem with generated buffer histories ---------------------------------


def _c1():
    result = check_spec(SPECS / "agent_a1.yaml")
    assert result.system is not None
    return result.system.subsystem("c1")


C1 = _c1()
MEM = {n: f.init for n, f in C1.memory.items()}


def _pose(draw, scale=0.3):
    xyz = draw(st.lists(st.floats(-scale, scale), min_size=3, max_size=3))
    rpy = draw(st.lists(st.floats(-0.3, 0.3), min_size=3, max_size=3))
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))


@st.composite
def histories(draw):
    """Steps of c1 with generated arrivals: gripper reports (pose, measured opening) and
    camera measurements, some of them exactly at the grasp or release pose."""
    events = []
    for i in range(draw(st.integers(5, 60))):
        X_0E = pin.SE3(pin.rpy.rpyToMatrix(np.pi, 0, 0), np.array([-0.2, 0.4, 0.2])) * _pose(
            draw, 0.05
        )
        kind = draw(st.sampled_from(["none", "gripper", "cube_far", "cube_at_grasp", "at_release"]))
        small = pin.SE3(
            pin.rpy.rpyToMatrix(0, 0, draw(st.floats(-0.01, 0.01))),
            np.array(draw(st.lists(st.floats(-0.0005, 0.0005), min_size=3, max_size=3))),
        )
        if kind == "at_release":
            X_0E = MEM["T_0_P"] * MEM["T_EP_d"].inverse() * small
        w = draw(st.floats(0.03, 0.06))
        w_c = draw(st.sampled_from(["open", "on_cube", "empty"]))
        events.append((kind, X_0E, small, w, w_c, i))
    return events


def _opening(kind: str, w: float) -> float:
    return {"open": MEM["w_max"], "on_cube": w, "empty": w - MEM["k"]}[kind]


@SETTINGS
@given(histories())
def test_a1_status_changes_only_through_the_grasp_and_release_branches(events):
    runner = SubsystemRunner(C1, check_contracts=True)
    runner.deliver("x_e", {"T_0E_c": events[0][1], "w_c": MEM["w_max"]})
    for kind, X_0E, small, w, w_c, i in events:
        t = i * 0.01
        runner.deliver("x_e", {"T_0E_c": X_0E, "w_c": _opening(w_c, w)})
        if kind == "cube_far":
            far = MEM["T_0_C"].inverse() * X_0E * pin.SE3(np.eye(3), np.array([0.1, 0, 0.1]))
            runner.deliver("x_r", {"T_CG_c": far, "w": w, "t_img": t})
        elif kind == "cube_at_grasp":
            X_CG = MEM["T_0_C"].inverse() * X_0E * small * MEM["T_EG_d"]
            runner.deliver("x_r", {"T_CG_c": X_CG, "w": w, "t_img": t})
        before = runner.memory["STATUS"]
        result = runner.step(t)
        runner.commit(result)
        after = runner.memory["STATUS"]
        command = result.writes["y_e"]
        if result.behaviour == "Idle":
            assert result.steps == 1 and result.ended
            assert command["w_e"] == MEM["w_max"]  # the fingers open
            x, y = X_0E.translation[:2]
            if not (-0.45 <= x <= -0.03 and 0.15 <= y <= 0.65):  # outside the camera's view
                assert np.array_equal(command["T_E_dpc"].homogeneous, np.eye(4))  # hold still
            else:  # over the view: towards the waiting pose, never away from it
                gap = np.linalg.norm((X_0E.inverse() * MEM["T_0_W"]).translation)
                moved = X_0E * command["T_E_dpc"]
                assert np.linalg.norm((moved.inverse() * MEM["T_0_W"]).translation) < gap + 1e-9
        if before == "FREE" and after == "BUSY":
            assert result.behaviour == "Pick" and command["w_e"] < MEM["w_max"]  # the grasp branch
        if before == "BUSY" and after == "FREE":
            assert result.behaviour == "Place"
            released = command["w_e"] == MEM["w_max"]
            slipped = runner.inputs["x_e"]["w_c"] < runner.memory["w_p"] + 0.002
            assert released or slipped  # the release branch, or the cube slipped out
        if result.behaviour == "Pick" and after == "FREE" and result.ended:
            assert runner.memory["give_up"]  # Pick ends without a grasp only by giving up


def test_a1_scripted_cycle_goes_free_busy_free():
    """The branches the property guards are really taken: grasp, then carry, then release."""
    runner = SubsystemRunner(C1, check_contracts=True)
    X_0E = pin.SE3(pin.rpy.rpyToMatrix(np.pi, 0, 0), np.array([-0.2, 0.4, 0.2]))
    cube = MEM["T_0_C"].inverse() * X_0E * MEM["T_EG_d"]
    steps = []

    def step(t, w_c, measure=False):
        runner.deliver(
            "x_e", {"T_0E_c": X_0E if runner.memory["STATUS"] == "FREE" else where[0], "w_c": w_c}
        )
        if measure:
            runner.deliver("x_r", {"T_CG_c": cube, "w": 0.05, "t_img": t})
        result = runner.step(t)
        runner.commit(result)
        steps.append((result.behaviour, runner.memory["STATUS"], result.writes["y_e"]["w_e"]))

    where = [X_0E]
    # settle_first: no closing before the track holds 4 measurements; then the command held
    # in flight from the settling steps dies down over the grasp pose, and the fingers close
    for i in range(40):
        step(0.04 * i, 0.08, measure=True)
        if steps[-1][2] != MEM["w_max"]:
            break
        assert steps[-1][:2] == ("Pick", "FREE")  # open, not yet closing
    assert i >= 3  # not before the fourth measurement
    assert steps[-1] == ("Pick", "FREE", pytest.approx(0.05 - MEM["k"]))  # at the grasp pose: close
    t = 0.04 * i
    step(t + 0.01, 0.05)  # the fingers reach the cube
    step(t + 0.02, 0.05)  # and stall on it: taken
    assert steps[-1][:2] == ("Pick", "BUSY")
    step(t + 0.03, 0.05)  # far from the container: carry on, still gripping
    assert steps[-1] == ("Place", "BUSY", pytest.approx(0.05 - MEM["k"]))
    # over the container, at the first cube's release spot (release_spot's first of its grid)
    (spot_block,) = (
        b
        for tr in C1.behaviours["Place"].transitions
        for b in tr.blocks
        if b.call.endswith(":release_spot")
    )
    x, y = spot_block.params["spots"][0]
    spot = pin.SE3(np.eye(3), np.array([float(x), float(y), 0.0]))
    where[0] = MEM["T_0_P"] * spot * MEM["T_EP_d"].inverse()
    for j in range(10):  # over the container: once the command in flight has died down, open
        step(t + 0.04 + j * 0.01, 0.05)
        if steps[-1][2] == MEM["w_max"]:
            break
    assert steps[-1] == ("Place", "BUSY", MEM["w_max"])
    step(t + 0.2, 0.079)  # open: the cube is dropped
    assert steps[-1][:2] == ("Place", "FREE")


def test_trace_lines_are_valid_json_and_flushed_before_the_end(tmp_path):
    """Read while the run goes on, the file holds every record so far, each a whole line
    of strict JSON; the end record comes last."""
    path = write_spec(tmp_path, (SPECS / "examples" / "counter.yaml").read_text())
    trace_path = tmp_path / "t.jsonl"
    interp = Interpreter(load(path), trace=TraceWriter(trace_path, header={"spec": "x"}))
    seen: list[tuple[int, list[str]]] = []

    def look(t_ms: int) -> None:
        seen.append((t_ms, trace_path.read_text(encoding="utf-8").splitlines(keepends=True)))

    interp.run(500, progress=look, progress_every_ms=100)
    final = trace_path.read_text(encoding="utf-8").splitlines(keepends=True)
    assert len(seen) == 5 and final[0].startswith('{"type":"header"')
    for t_ms, lines in seen:
        assert lines == final[: len(lines)]  # what was there stays, nothing half written
        records = [json.loads(line, parse_constant=_no_constant) for line in lines]
        assert all(line.endswith("\n") for line in lines)
        assert [r["type"] for r in records].count("end") == 0
        steps = [r for r in records if r["type"] == "step"]
        # every step before t_ms is on disk already: c every 100 ms, ticker every 30, from 0
        assert len(steps) == -(-t_ms // 100) + -(-t_ms // 30), t_ms
    records = [json.loads(line, parse_constant=_no_constant) for line in final]
    assert records[-1]["type"] == "end" and records[0]["type"] == "header"


def _no_constant(name: str) -> None:
    raise AssertionError(f"{name} in a trace line: not strict JSON")
