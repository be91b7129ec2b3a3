"""What the structure, FSM and DFD views draw, read from their neutral graphs."""

from __future__ import annotations

import pytest

from redcube.export.dfd import dfd_graph, port_label
from redcube.export.diagrams import diagrams
from redcube.export.graph import GraphBuilder
from redcube.export.views import SELECT, START, fsm_graph, structure_graph
from redcube.expr.bound import Ref
from redcube.expr.render import to_unicode
from redcube.spec.types import ValueType


def edges(graph, kind=None):
    return [(e.source, e.target, e.label) for e in graph.edges if kind is None or e.kind == kind]


def test_builder_refuses_dangling_edges_and_id_clashes() -> None:
    g = GraphBuilder("g", "g")
    g.node("a", "A", "block")
    with pytest.raises(ValueError):
        g.edge("a", "missing")
    with pytest.raises(ValueError):
        g.cluster("a", "clash", "agent")
    with pytest.raises(ValueError):
        g.node("b", "B", "no such kind")
    g.node("a", "again", "block")
    g.edge("a", "a")
    g.edge("a", "a")
    built = g.build()
    assert [n.label for n in built.nodes] == ["A"]
    assert len(built.edges) == 1


def test_structure_connects_buffers_to_their_peers(traffic) -> None:
    g = structure_graph(traffic.system)
    data = edges(g, "data")
    assert ("buf:controller.y_l", "buf:lamps.x_c", "") in data
    assert ("buf:button.y_c", "buf:controller.x_b", "") in data
    assert ("dev:B1", "buf:button.x_B", "") in data
    assert ("buf:lamps.y_L", "dev:L1", "") in data
    assert ("sub:controller.core", "mem:controller", "") in edges(g, "memory")
    assert "Δt = 100 ms" in g.node("sub:controller.core").label
    assert g.node("buf:controller.y_l").label.splitlines() == [
        "output y_l", "red: bool", "amber: bool", "green: bool"]
    clusters = {c.id: c for c in g.all_clusters()}
    assert [c.id for c in clusters["agent:crossing"].clusters] == [
        "sub:controller", "sub:button", "sub:lamps"]


def test_structure_marks_extensions(a1) -> None:
    g = structure_graph(a1.system)
    assert g.node("dev:E1").extension  # its output w_c extends the seed
    assert "w_c: float [m] (extension)" in g.node("buf:e1_1.x_E").label


def test_fsm_has_one_selection_edge_per_initial_condition(traffic) -> None:
    sub = traffic.system.subsystem("controller")
    g = fsm_graph(sub)
    select = edges(g, "select")
    assert [(t, label) for _, t, label in select] == [
        (f"fsm:b.{b.name}", to_unicode(b.initial)) for b in sub.behaviours.values()]
    assert all(s == SELECT for s, _, _ in select)
    assert edges(g, "start") == [(START, SELECT, "")]
    assert sorted(s for s, _, _ in edges(g, "end")) == sorted(f"fsm:b.{n}" for n in sub.behaviours)
    assert g.node("fsm:b.Cycle").label == "Cycle\nterminal: phase = GREEN"


def test_a_behaviour_that_never_ends_has_no_way_back(traffic) -> None:
    g = fsm_graph(traffic.system.subsystem("button"))
    assert edges(g, "select") == [(SELECT, "fsm:b.Sense", "true")]
    assert edges(g, "end") == []
    assert g.node("fsm:b.Sense").label == "Sense\nnever ends"


def test_fsm_of_a_subsystem_with_no_valid_behaviour_says_so(a1) -> None:
    for sub in a1.system.subsystems():
        g = fsm_graph(sub)
        if not sub.behaviours:
            assert [n.kind for n in g.nodes] == ["note"]
        else:
            assert len(edges(g, "select")) == len(sub.behaviours)


def test_dfd_follows_results_across_transition_functions(traffic) -> None:
    sub = traffic.system.subsystem("controller")
    g = dfd_graph(sub, sub.behaviours["Cycle"])
    data = edges(g)
    assert ("src:mem.phase", "blk:advance_phase", "") in data
    assert ("blk:advance_phase", "blk:lamp_pattern", "next_phase as phase") in data
    assert ("blk:advance_phase", "dst:0.phase", "next_phase") in data
    assert ("blk:lamp_pattern", "dst:1.red", "") in data  # the result is named as the field
    titles = {c.id: c.label for c in g.all_clusters()}
    assert titles["tr:0"] == "transition function → memory"
    assert titles["dst:1"] == "output buffer y_l"


def test_dfd_draws_constants_and_when_conditions(traffic) -> None:
    ctrl = traffic.system.subsystem("controller")
    g = dfd_graph(ctrl, ctrl.behaviours["Rest"])
    assert g.node("const:0.green").label == "true"
    assert ("const:0.green", "dst:0.green", "") in edges(g)
    button = traffic.system.subsystem("button")
    g = dfd_graph(button, button.behaviours["Sense"])
    titles = {c.id: c.label for c in g.all_clusters()}
    assert titles["dst:0"] == "output buffer y_c, written when request"
    assert ("src:in.x_B.pressed", "dst:1.was_pressed", "") in edges(g)


def test_dfd_marks_extension_blocks(traffic) -> None:
    lamps = traffic.system.subsystem("lamps")
    node = dfd_graph(lamps, lamps.behaviours["Hold"]).node("blk:interlock")
    assert node.extension and node.label == "safe lamps\ninterlock()\n(extension)"


@pytest.mark.parametrize(("port", "ref", "expected"), [
    ("w", Ref("input", "x_r", "w", ValueType("float")), ""),
    ("X_0E", Ref("input", "x_e", "T_0E_c", ValueType("pose")), "as X_0E"),
    ("motion", Ref("local", "motion", None, ValueType("pose")), "motion"),
    ("error", Ref("local", "X_EG", None, ValueType("pose")), "X_EG as error"),
    ("k", Ref("memory", "k", None, ValueType("float")), ""),
])
def test_port_labels(port: str, ref: Ref, expected: str) -> None:
    assert port_label(port, ref) == expected


def test_every_behaviour_with_transitions_of_agent_a1_has_a_dfd(a1) -> None:
    names = {d.name for d in diagrams(a1.system, ["dfd"])}
    wanted = {f"dfd_{s.name}_{b.name}" for s in a1.system.subsystems()
              for b in s.behaviours.values() if b.transitions}
    assert names == wanted and "dfd_c1_Pick" in names


def test_views_can_be_chosen(traffic) -> None:
    assert [d.view for d in diagrams(traffic.system, ["structure"])] == ["structure"]
    assert {d.view for d in diagrams(traffic.system, ["fsm"])} == {"fsm"}
