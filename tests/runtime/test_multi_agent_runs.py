"""Systems of several agents: inter-agent buffers follow the rules of buffers inside an agent
(docs/semantics.md, "Systems of several agents"), and subsystems are named by key."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from redcube.runtime.engine import Interpreter
from redcube.runtime.session import RunOptions, run_system
from tests.conftest import SPECS
from tests.runtime.helpers import load, run_trace, steps_of, without_timing, write_spec

TOKEN_RING = SPECS / "examples" / "token_ring.yaml"


def ring_copy(tmp_path: Path) -> Path:
    """The example copied where its trace may be written (run_trace writes it beside)."""
    return write_spec(tmp_path, TOKEN_RING.read_text(encoding="utf-8"), "token_ring.yaml")


def agent(name: str, prev: str, nxt: str, *, period: int, hold: int, has: bool, receptor=None):
    """An agent whose control subsystem `c` keeps a token for `hold` steps and passes it to
    agent `nxt` (input from `prev`), with an optional private virtual receptor `r` of
    period `receptor` whose count `c` reads while it waits."""
    c: dict = {
        "kind": "control",
        "period_ms": period,
        "memory": {
            "has": {"type": "bool", "init": has},
            "token": {"type": "int", "init": 0},
            "hold": {"type": "int", "init": hold},
            "seen": {"type": "int", "init": 0},
        },
        "inputs": {"x_t": {"from": f"{prev}.c.y_t"}},
        "outputs": {"y_t": {"to": f"{nxt}.c.x_t", "fields": {"token": {"type": "int"}}}},
        "behaviours": {
            "Hold": {
                "initial": "has",
                "terminal": "steps >= hold",
                "transitions": [
                    {
                        "target": "y_t",
                        "when": "steps >= hold",
                        "blocks": [
                            {"call": "blocks_for_tests:increment", "in": {"value": "token"}}
                        ],
                        "set": {"token": "next"},
                    },
                    {
                        "target": "memory",
                        "when": "steps >= hold",
                        "set": {"has": {"value": False}, "token": "next"},
                    },
                ],
            },
            "Wait": {"initial": "not has and not new(x_t)", "terminal": True},
            "Take": {
                "initial": "not has and new(x_t)",
                "terminal": True,
                "transitions": [
                    {"target": "memory", "set": {"has": {"value": True}, "token": "x_t.token"}}
                ],
            },
        },
    }
    subsystems = {"c": c}
    if receptor is not None:
        c["inputs"]["x_r"] = {"from": "r.y"}
        c["behaviours"]["Wait"]["transitions"] = [
            {"target": "memory", "when": "new(x_r)", "set": {"seen": "x_r.count"}}
        ]
        subsystems["r"] = {
            "kind": "virtual_receptor",
            "period_ms": receptor,
            "memory": {"count": {"type": "int", "init": 0}},
            "outputs": {"y": {"to": "c.x_r", "fields": {"count": {"type": "int"}}}},
            "behaviours": {
                "Tick": {
                    "initial": True,
                    "terminal": False,
                    "transitions": [
                        {
                            "target": "y",
                            "blocks": [
                                {"call": "blocks_for_tests:increment", "in": {"value": "count"}}
                            ],
                            "set": {"count": "next"},
                        },
                        {"target": "memory", "set": {"count": "next"}},
                    ],
                }
            },
        }
    return name, subsystems


def ring(agents: list[tuple[str, dict]], name: str = "ring") -> str:
    """The spec text of a system of `agents`, listed in that order."""
    doc = {"redcube": 1, "name": name, "agents": {n: {"subsystems": s} for n, s in agents}}
    return yaml.safe_dump(doc, sort_keys=False)


def two(period1=20, period2=30, hold1=3, hold2=2, has2=False, receptors=(None, None)):
    return [
        agent("a1", "a2", "a2", period=period1, hold=hold1, has=True, receptor=receptors[0]),
        agent("a2", "a1", "a1", period=period2, hold=hold2, has=has2, receptor=receptors[1]),
    ]


def hand_overs(records: list[dict]) -> tuple[list[tuple], list[tuple]]:
    """(t_ms, sender, token) of every token sent, (t_ms, taker, token) of every one taken."""
    sent = [
        (r["t_ms"], r["sub"], r["writes"]["y_t"]["token"])
        for r in steps_of(records)
        if "y_t" in r.get("writes", {})
    ]
    taken = [
        (r["t_ms"], r["sub"], r["memory"]["token"])
        for r in steps_of(records)
        if r["behaviour"] == "Take"
    ]
    return sent, taken


def test_the_token_ring_hands_the_token_over_at_the_takers_next_step(tmp_path):
    records, interp = run_trace(ring_copy(tmp_path), 1000)
    assert set(interp.runners) == {"a1.c", "a2.c"}
    sent, taken = hand_overs(records)
    assert [s[2] for s in sent] == list(range(1, len(sent) + 1))  # every pass counted once
    assert len(sent) >= 10 and len(taken) in (len(sent), len(sent) - 1)
    period = {"a1.c": 20, "a2.c": 30}
    for (t_send, sender, token), (t_take, taker, got) in zip(sent, taken, strict=False):
        assert taker != sender and got == token
        # Taken at the taker's first step after the tick of the write: a step in the same
        # tick reads the state before it.
        assert t_take == (t_send // period[taker] + 1) * period[taker]
    # The first hand-overs, as docs/semantics.md tells them: a1.c keeps the token for 3
    # steps of 20 ms (t = 0, 20, 40) and sends it at 40; a2.c, at 0 and 30 waiting, takes it
    # at 60; keeps it at 60 and 90 and sends it at 90... and at 120 a1.c steps too but
    # reads the state before a2.c's write: it takes the token at 140.
    assert sent[:2] == [(40, "a1.c", 1), (120, "a2.c", 2)]
    assert taken[:2] == [(60, "a2.c", 1), (140, "a1.c", 2)]
    same_tick = [r for r in steps_of(records, "a1.c") if r["t_ms"] == 120]
    assert same_tick[0]["behaviour"] == "Wait" and same_tick[0]["atoms"].startswith(
        "new(x_t) = false"
    )


def test_new_on_an_inter_agent_buffer_is_consumed_by_the_step_that_reads_it(tmp_path):
    records, _ = run_trace(ring_copy(tmp_path), 600)
    for sub in ("a1.c", "a2.c"):
        takes = [r for r in steps_of(records, sub) if r["behaviour"] == "Take"]
        assert takes and all(r["consumed"] == ["x_t"] for r in takes)
        # After a Take, new(x_t) is false again until the next hand-over: no step takes twice.
        behaviours = [r["behaviour"] for r in steps_of(records, sub)]
        assert all(
            not (a == "Take" and b == "Take")
            for a, b in zip(behaviours, behaviours[1:], strict=False)
        )


def test_reports_and_traces_name_subsystems_by_agent(tmp_path):
    trace, report = tmp_path / "t.jsonl", tmp_path / "r.json"
    system = load(TOKEN_RING)
    result = run_system(system, RunOptions(duration_s=0.3, trace=trace, report=report))
    assert result.outcome.reason == "duration"
    data = json.loads(report.read_text())
    assert set(data["subsystems"]) == set(data["behaviours"]) == set(data["final_memory"])
    assert set(data["subsystems"]) == {"a1.c", "a2.c"}
    assert data["subsystems"]["a1.c"]["steps"] == 15 and data["subsystems"]["a2.c"]["steps"] == 10
    header = json.loads(trace.read_text().splitlines()[0])
    assert header["subsystems"] == {"a1.c": 20, "a2.c": 30}
    assert header["layout"]["a1.c"]["inputs"]["x_t"]["from"] == "a2.c.y_t"
    assert header["layout"]["a2.c"]["outputs"]["y_t"]["to"] == "a1.c.x_t"
    assert header["initial_memory"]["a1.c"]["has"] is True
    assert header["initial_memory"]["a2.c"]["has"] is False


def test_each_agents_private_buffers_stay_in_the_agent(tmp_path):
    # Both agents have a receptor r and a control subsystem c: a1.r ticks every 10 ms, a2.r
    # every 40 ms, and each c sees its own agent's count only.
    path = write_spec(tmp_path, ring(two(20, 20, receptors=(10, 40))))
    records, interp = run_trace(path, 400)
    assert set(interp.runners) == {"a1.c", "a1.r", "a2.c", "a2.r"}
    for sub, every in (("a1.c", 10), ("a2.c", 40)):
        seen = [r["memory"]["seen"] for r in steps_of(records, sub) if "memory" in r]
        seen = [s for s in seen if s]
        assert seen, sub
        for r in steps_of(records, sub):
            if "memory" in r and r["memory"]["seen"] and r["behaviour"] == "Wait":
                # the count r wrote at its last step before this tick
                assert r["memory"]["seen"] == (r["t_ms"] - 1) // every + 1


def test_a_cycle_between_agents_of_the_same_period_has_no_deadlock_and_no_order(tmp_path):
    # Both hold a token at the start and pass it at every step: each sends in the same tick
    # as the other, and each reads the other's write of the tick before.
    path = write_spec(tmp_path, ring(two(10, 10, hold1=1, hold2=1, has2=True)))
    records, _ = run_trace(path, 100)
    for sub in ("a1.c", "a2.c"):
        assert [r["behaviour"] for r in steps_of(records, sub)] == ["Hold", "Take"] * 5
        sent = [r["writes"]["y_t"]["token"] for r in steps_of(records, sub) if "writes" in r]
        assert sent == [1, 2, 3, 4, 5]
    ticks = [(r["t_ms"], r["sub"]) for r in steps_of(records)]
    assert ticks == sorted(ticks)  # within a tick, in key order


def test_agents_at_different_time_steps_run_at_the_gcd(tmp_path):
    system = load(write_spec(tmp_path, ring(two(20, 30, receptors=(None, 45)))))
    assert system.base_step_ms == 5
    interp = Interpreter(system)
    interp.run(180)
    assert {k: t["steps"] for k, t in interp.timing().items()} == {
        "a1.c": 9,
        "a2.c": 6,
        "a2.r": 4,
    }


# -- the listing order of agents and subsystems does not change the trace -------------------

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
NAMES = ("a1", "a2", "b", "left", "z")


@st.composite
def systems(draw):
    """A ring of 2-3 agents with generated periods, holds, tokens and private receptors,
    and the same system listed in another order (agents, and subsystems in each agent)."""
    n = draw(st.integers(2, 3))
    names = draw(st.lists(st.sampled_from(NAMES), min_size=n, max_size=n, unique=True))
    has = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    agents = []
    for i, name in enumerate(names):
        agents.append(
            agent(
                name,
                names[i - 1],
                names[(i + 1) % n],
                period=draw(st.sampled_from([10, 20, 30])),
                hold=draw(st.integers(1, 3)),
                has=has[i],
                receptor=draw(st.sampled_from([None, 10, 15])),
            )
        )
    order = draw(st.permutations(range(n)))
    flips = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    reordered = []
    for i in order:
        name, subs = agents[i]
        items = list(subs.items())
        reordered.append((name, dict(reversed(items) if flips[i] else items)))
    return ring(agents), ring(reordered)


def _run(folder: Path, text: str, name: str) -> tuple[list[dict], dict]:
    """The trace's records (header without its spec path, steps without compute times) and
    the report (without times) of a 0.3 s run of the spec `text`."""
    spec, trace = write_spec(folder, text, f"{name}.yaml"), folder / f"{name}.jsonl"
    result = run_system(load(spec), RunOptions(duration_s=0.3, trace=trace))
    assert result.outcome.reason == "duration", result.outcome.message
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    del records[0]["spec"]
    report = {k: v for k, v in result.report.items() if "time" not in k and k != "spec"}
    report["subsystems"] = {k: v["steps"] for k, v in report["subsystems"].items()}
    return without_timing(records), report


@SETTINGS
@given(systems())
def test_the_listing_order_of_agents_does_not_change_the_trace(case):
    text, reordered = case
    with tempfile.TemporaryDirectory() as tmp:
        records, report = _run(Path(tmp), text, "listed")
        again, report_again = _run(Path(tmp), reordered, "reordered")
    # Record for record, the header included (its subsystems in key order), as JSON text.
    assert [json.dumps(r) for r in records] == [json.dumps(r) for r in again]
    assert json.dumps(report) == json.dumps(report_again)
    assert list(report["final_memory"]) == sorted(report["final_memory"])
    # Each Take takes the token its peer agent sent last before this tick (a write in the
    # same tick is not seen): what a step reads is the state before the tick.
    layout = records[0]["layout"]
    prev = {k: v["inputs"]["x_t"]["from"].rpartition(".")[0] for k, v in layout.items()
            if "x_t" in v["inputs"]}  # fmt: skip
    sent, taken = hand_overs(records)
    for t, taker, got in taken:
        before = [token for t_s, sender, token in sent if sender == prev[taker] and t_s < t]
        assert before and got == before[-1]


RELAY = """
redcube: 1
name: relay
plant: {model: scripted, scenario: relay_scenario.yaml}
devices:
  S: {kind: real_receptor, period_ms: 10, outputs: {v: {type: int}}}
  L: {kind: real_effector, period_ms: 10, inputs: {v: {type: int}}}
agents:
  a1:
    subsystems:
      r:
        kind: virtual_receptor
        period_ms: 10
        inputs: {z: {from: S}}
        outputs: {y: {to: c.x, fields: {v: {type: int}}}}
        behaviours:
          Pass: {initial: true, terminal: false, transitions: [{target: y, set: {v: z.v}}]}
      c:
        kind: control
        period_ms: 20
        inputs: {x: {from: r.y}}
        outputs: {y: {to: a2.c.x, fields: {v: {type: int}}}}
        behaviours:
          Idle: {initial: not new(x), terminal: true}
          Send:
            initial: new(x)
            terminal: true
            transitions: [{target: y, set: {v: x.v}}]
  a2:
    subsystems:
      c:
        kind: control
        period_ms: 20
        inputs: {x: {from: a1.c.y}}
        outputs: {y: {to: e.x, fields: {v: {type: int}}}}
        behaviours:
          Idle: {initial: not new(x), terminal: true}
          Send:
            initial: new(x)
            terminal: true
            transitions: [{target: y, set: {v: x.v}}]
      e:
        kind: virtual_effector
        period_ms: 10
        inputs: {x: {from: c.y}}
        outputs: {y: {to: L, fields: {v: {type: int}}}}
        behaviours:
          Idle: {initial: not new(x), terminal: true}
          Drive:
            initial: new(x)
            terminal: true
            transitions: [{target: y, set: {v: x.v}}]
"""

RELAY_SCENARIO = """
seed: 0
duration_s: 0.2
devices:
  S:
    v:
      initial: 0
      steps:
        - {t: 0.05, value: 7}
"""


def test_devices_of_different_agents_are_sensed_and_driven_by_key(tmp_path):
    # S (a1's) is read by a1.r, relayed a1.c -> a2.c (between agents) -> a2.e, which drives
    # a2's device L: each hop takes the reader's next step.
    (tmp_path / "relay_scenario.yaml").write_text(RELAY_SCENARIO, encoding="utf-8")
    path = write_spec(tmp_path, RELAY, "relay.yaml")
    trace = tmp_path / "relay.jsonl"
    result = run_system(load(path), RunOptions(trace=trace))
    assert result.outcome.reason == "duration", result.outcome.message
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    commands = [(r["t_ms"], r["values"]["v"]) for r in records if r["type"] == "actuate"]
    # S reads 0, then 7 from 50 ms. a1.r passes what it senses every 10 ms; a1.c (20 ms)
    # sends it on at its next step, a2.c (20 ms) at its next, a2.e (10 ms) drives L at its
    # next: the first 0 reaches L at 50 ms (r 0, a1.c 20, a2.c 40, e 50), the first 7 at
    # 90 ms (r 50, a1.c 60, a2.c 80, e 90); a2.c sends every 20 ms, so L is driven every 20.
    assert commands == [(50, 0), (70, 0)] + [(t, 7) for t in range(90, 200, 20)]
    assert {r["sub"] for r in steps_of(records)} == {"a1.c", "a1.r", "a2.c", "a2.e"}
    assert set(result.report["final_memory"]) == {"a1.c", "a1.r", "a2.c", "a2.e"}
