"""The structure view and the FSM view, built from the checked intermediate form.

Structure (the seed's figures 1 and 2): each agent is a cluster of its subsystems; each
subsystem is a cluster of its core (name and time step), its internal memory and its
buffers; edges run from every output buffer to the input buffer (or real effector) it is
copied to, and from every real receptor or effector to the input buffer it fills.

FSM (figures 3, 10, 16): the formalism selects a behaviour whenever none is active, by the
one initial condition that holds, and returns to selection when the active behaviour's
terminal condition holds. So the drawing has one selection node, an edge from it to every
behaviour labelled with that behaviour's initial condition, and an edge back from every
behaviour that can end; the terminal condition is written on the state.
"""

from __future__ import annotations

from redcube.export.graph import Graph, GraphBuilder
from redcube.expr.bound import Lit
from redcube.expr.parse import Node as Predicate
from redcube.expr.render import to_unicode
from redcube.spec import ir

SELECT = "fsm:select"
START = "fsm:start"


def field_line(f: ir.Field) -> str:
    """'w: float [m]', marked when the field extends the seed."""
    return f"{f.name}: {f.vtype}" + (" (extension)" if f.extension else "")


def buffer_label(buf: ir.Buffer) -> str:
    head = ("input " if buf.direction == "in" else "output ") + buf.name
    return "\n".join([head, *(field_line(f) for f in buf.fields.values())])


def _buffer_is_extension(buf: ir.Buffer) -> bool:
    return bool(buf.extension) or any(f.extension for f in buf.fields.values())


def structure_graph(system: ir.System) -> Graph:
    """Agents, subsystems with memory, buffers and time steps, devices, and the data paths."""
    g = GraphBuilder("structure", f"{system.name}: structure", "LR")
    for dev in system.devices.values():
        kind = dev.kind.replace("_", " ")
        g.node(f"dev:{dev.name}", f"{dev.name}\n{kind}\nΔt = {dev.period_ms} ms", "device",
               extension=any(f.extension for f in (*dev.inputs.values(), *dev.outputs.values())))
    for agent in system.agents.values():
        agent_cluster = g.cluster(f"agent:{agent.name}", f"agent {agent.name}", "agent")
        for sub in agent.subsystems.values():
            _subsystem_cluster(g, sub, agent_cluster)
    for sub in system.subsystems():
        _buffer_edges(g, sub)
    return g.build()


def _subsystem_cluster(g: GraphBuilder, sub: ir.Subsystem, parent: str) -> None:
    cluster = g.cluster(f"sub:{sub.name}", f"{sub.name}: {sub.title}", "subsystem", parent)
    core = g.node(f"sub:{sub.name}.core", f"{sub.name}\nΔt = {sub.period_ms} ms", "subsystem",
                  cluster=cluster)
    if sub.memory:
        lines = ["memory", *(field_line(f) for f in sub.memory.values())]
        memory = g.node(f"mem:{sub.name}", "\n".join(lines), "memory", cluster=cluster,
                        extension=any(f.extension for f in sub.memory.values()))
        g.edge(core, memory, kind="memory")
    for buf in (*sub.inputs.values(), *sub.outputs.values()):
        node = g.node(f"buf:{sub.name}.{buf.name}", buffer_label(buf), "buffer", cluster=cluster,
                      extension=_buffer_is_extension(buf))
        if buf.direction == "in":
            g.edge(node, core)
        else:
            g.edge(core, node)


def _buffer_edges(g: GraphBuilder, sub: ir.Subsystem) -> None:
    """Output buffer → peer input buffer or real effector; real device → input buffer."""
    for buf in sub.outputs.values():
        own = f"buf:{sub.name}.{buf.name}"
        peer = f"dev:{buf.peer}" if buf.peer_is_device else f"buf:{buf.peer}.{buf.peer_buffer}"
        if g.has(peer):
            g.edge(own, peer)
    for buf in sub.inputs.values():
        if buf.peer_is_device and g.has(f"dev:{buf.peer}"):
            g.edge(f"dev:{buf.peer}", f"buf:{sub.name}.{buf.name}")


def never(node: Predicate) -> bool:
    """Whether a bound condition is the constant false (a behaviour that never ends)."""
    return isinstance(node, Lit) and node.value is False


def behaviour_label(b: ir.Behaviour) -> str:
    ending = "never ends" if never(b.terminal) else f"terminal: {to_unicode(b.terminal)}"
    return f"{b.name}\n{ending}"


def fsm_graph(sub: ir.Subsystem) -> Graph:
    """The subsystem's FSM: start → selection → behaviour (initial) → selection (terminal)."""
    g = GraphBuilder(f"fsm_{sub.name}", f"{sub.name}: FSM of the {sub.title}", "TB")
    if not sub.behaviours:
        g.node("fsm:none", f"no behaviour of {sub.name} was built\n(see the errors)", "note")
        return g.build()
    g.node(START, "", "start")
    g.node(SELECT, "selection", "selection")
    g.edge(START, SELECT, kind="start")
    for b in sub.behaviours.values():
        state = g.node(f"fsm:b.{b.name}", behaviour_label(b), "behaviour",
                       extension=bool(b.extension))
        g.edge(SELECT, state, to_unicode(b.initial), kind="select")
    for b in sub.behaviours.values():
        if not never(b.terminal):
            g.edge(f"fsm:b.{b.name}", SELECT, kind="end")
    return g.build()
