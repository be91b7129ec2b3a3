"""Property tests: for generated valid specs, the diagrams show every part of the system.

Specs are generated as dicts (a control subsystem, up to two virtual effectors it commands
and an optional virtual receptor that reports to it), with bool memory, an enum `mode`
whose values select the behaviours, and data flows through the traffic-light example's
blocks; they are written as YAML and checked with `check_spec` like any user's file.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mermaid_rules import check as check_mermaid

from redcube.export.diagrams import diagrams, render_text
from redcube.export.dot import quote
from redcube.export.mermaid import label
from redcube.export.views import SELECT, never
from redcube.expr.render import to_unicode
from redcube.spec.load import check_spec

MODULE = "redcube.agents.examples.traffic_light"
BOOL_BLOCKS = {
    "interlock": (("red", "amber", "green"), ("red_on", "amber_on", "green_on")),
    "rising_edge": (("pressed", "was_pressed"), ("request",)),
    "lamp_pattern": (("phase",), ("red", "amber", "green")),
}
NAMES = ["Idle", "Pick", "Place", "Move", "Wait", "Hold"]
LABELS = st.sampled_from([None, "plain", 'with "quotes"', "back\\slash", "a # b; <c> & d",
                          "two\nlines", "¬ ∧ ∨", "[x] {y} |z|"])


@st.composite
def behaviours(draw, inputs: dict[str, list[str]], outputs: dict[str, list[str]],
               memory: list[str]) -> dict:
    names = draw(st.lists(st.sampled_from(NAMES), min_size=1, max_size=4, unique=True))
    out = {}
    for i, name in enumerate(names):
        initial = "true" if len(names) == 1 else f"mode == M{i}"
        terminal = draw(st.sampled_from(["true", "false", f"mode != M{i}", memory[0],
                                         f"not {memory[-1]}"]))
        out[name] = {"initial": initial, "terminal": terminal,
                     "transitions": draw(transitions(inputs, outputs, memory))}
        if draw(st.booleans()):
            out[name]["meaning"] = draw(LABELS) or "a behaviour"
    return out


@st.composite
def transitions(draw, inputs: dict[str, list[str]], outputs: dict[str, list[str]],
                memory: list[str]) -> list:
    available = list(memory) + [f"{b}.{f}" for b, fs in inputs.items() for f in fs]
    targets = [t for t in [*outputs, "memory"] if draw(st.booleans())]
    result, counter = [], 0
    for target in targets:
        blocks = []
        for _ in range(draw(st.integers(0, 3))):
            kind = draw(st.sampled_from(sorted(BOOL_BLOCKS)))
            reads, writes = BOOL_BLOCKS[kind]
            wiring = {p: "mode" if p == "phase" else draw(st.sampled_from(available))
                      for p in reads}
            renames = {w: f"v{counter}_{w}" for w in writes}
            block = {"call": f"{MODULE}:{kind}", "id": f"k{counter}", "in": wiring, "out": renames}
            caption = draw(LABELS)
            if caption is not None:
                block["label"] = caption
            blocks.append(block)
            available += list(renames.values())
            counter += 1
        fields = outputs.get(target) or draw(st.lists(st.sampled_from(memory), min_size=1,
                                                      unique=True))
        values = st.sampled_from(available) | st.builds(lambda v: {"value": v}, st.booleans())
        tr = {"target": target, "blocks": blocks, "set": {f: draw(values) for f in fields}}
        if draw(st.integers(0, 3)) == 0:
            tr["when"] = draw(st.sampled_from(available))
        result.append(tr)
    return result


@st.composite
def subsystem(draw, kind: str, period: int, inputs: dict[str, tuple[str, list[str]]],
              outputs: dict[str, tuple[str, list[str]]]) -> dict:
    memory = [f"b{i}" for i in range(draw(st.integers(1, 3)))]
    fields_in = {b: fs for b, (_, fs) in inputs.items()}
    fields_out = {b: fs for b, (_, fs) in outputs.items()}
    found = draw(behaviours(fields_in, fields_out, memory))
    modes = [f"M{i}" for i in range(len(found))]
    return {
        "kind": kind, "period_ms": period,
        "memory": {"mode": {"type": "enum", "values": modes, "init": "M0"},
                   **{m: {"type": "bool", "init": False} for m in memory}},
        "inputs": {b: {"from": peer} for b, (peer, _) in inputs.items()},
        "outputs": {b: {"to": peer, "fields": {f: {"type": "bool"} for f in fs}}
                    for b, (peer, fs) in outputs.items()},
        "behaviours": found,
    }


FIELDS = st.lists(st.sampled_from(["f0", "f1", "f2"]), min_size=1, max_size=3, unique=True)


@st.composite
def specs(draw) -> dict:
    effectors = draw(st.integers(0, 2))
    receptor = draw(st.booleans())
    c_out = {f"y_e{k}": (f"e{k}.x_c", draw(FIELDS)) for k in range(effectors)}
    c_in = {"x_r": ("r.y_c", draw(FIELDS))} if receptor else {}
    subs = {"c": draw(subsystem("control", 100, c_in, c_out))}
    for k in range(effectors):
        subs[f"e{k}"] = draw(subsystem("virtual_effector", draw(st.sampled_from([10, 20, 50])),
                                       {"x_c": (f"c.y_e{k}", c_out[f"y_e{k}"][1])}, {}))
    if receptor:
        subs["r"] = draw(subsystem("virtual_receptor", 40, {}, {"y_c": ("c.x_r", c_in["x_r"][1])}))
    return {"redcube": 1, "name": "generated", "agents": {"a": {"subsystems": subs}}}


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(spec=specs())
def test_diagrams_show_every_part(spec: dict, tmp_path: Path) -> None:
    path = tmp_path / "generated.yaml"
    path.write_text(yaml.safe_dump(spec, allow_unicode=True, sort_keys=False), encoding="utf-8")
    result = check_spec(path)
    assert result.ok, "\n".join(d.render(False) for d in result.diagnostics)
    system = result.system
    items = {d.name: d for d in diagrams(system)}
    structure = items["structure"].graph
    node_ids = {n.id for n in structure.nodes}
    for sub in system.subsystems():
        assert f"sub:{sub.name}.core" in node_ids
        for buf in (*sub.inputs.values(), *sub.outputs.values()):
            assert f"buf:{sub.name}.{buf.name}" in node_ids
            assert all(f in structure.node(f"buf:{sub.name}.{buf.name}").label for f in buf.fields)
        _check_fsm(items[f"fsm_{sub.name}"].graph, sub)
        for b in sub.behaviours.values():
            if b.transitions:
                _check_dfd(items[f"dfd_{sub.name}_{b.name}"], b)
    for d in items.values():
        assert check_mermaid(render_text(d, "mermaid")) == [], d.name


def _check_fsm(graph, sub) -> None:
    states = {f"fsm:b.{b.name}": b for b in sub.behaviours.values()}
    assert states.keys() <= {n.id for n in graph.nodes}
    select = [e for e in graph.edges if e.kind == "select"]
    assert sorted(e.target for e in select) == sorted(states)  # one edge per behaviour
    for e in select:
        assert e.source == SELECT and e.label == to_unicode(states[e.target].initial)
    for e in graph.edges:
        assert e.kind in ("select", "end", "start")
        if e.kind == "end":
            assert e.target == SELECT and not never(states[e.source].terminal)
    ends = {e.source for e in graph.edges if e.kind == "end"}
    assert ends == {s for s, b in states.items() if not never(b.terminal)}


def _check_dfd(diagram, behaviour) -> None:
    ids = {n.id for n in diagram.graph.nodes}
    dot, mermaid = render_text(diagram, "dot"), render_text(diagram, "mermaid")
    for tr in behaviour.transitions:
        if tr.target != "memory":
            assert f"output buffer {tr.target}" in dot
        for block in tr.blocks:
            assert f"blk:{block.id}" in ids
            head = block.label or block.id  # the label's text comes first in the node
            assert quote(head)[1:-1] in dot
            assert label(head)[1:-1] in mermaid
