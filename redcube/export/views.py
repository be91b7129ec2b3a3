"""The structure view and the FSM view, built from the checked intermediate form.

Structure (the seed's figures 1 and 2): each agent is a cluster of its subsystems; each
subsystem is a cluster of its core (name and time step), its internal memory and its
buffers; edges run from every output buffer to the input buffer (or real effector) it is
copied to, and from every real receptor or effector to the input buffer it fills. An
inter-agent buffer's edge runs between two agents' clusters and is drawn as a link.
Subsystems are named by key (`Subsystem.key`), so two agents' subsystems `c` are two nodes.

System (when there are several agents): one node per agent and per device, an edge per
inter-agent buffer from the sending agent to the receiving one, labelled with the two
buffers and the fields, and an edge between each device and the agent that binds it.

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


def inter_agent(sub: ir.Subsystem, buf: ir.Buffer) -> bool:
    """Whether `buf` connects `sub` to a subsystem of another agent."""
    return buf.peer_agent is not None and buf.peer_agent != sub.agent


def system_graph(system: ir.System) -> Graph:
    """The agents, the devices each binds, and the inter-agent buffers between them."""
    g = GraphBuilder("system", f"{system.name}: agents and their links", "LR")
    for agent in system.agents.values():
        lines = [f"agent {agent.name}"]
        lines += [f"{s.name}: {s.title}, Δt = {s.period_ms} ms" for s in agent.subsystems.values()]
        g.node(f"agent:{agent.name}", "\n".join(lines), "agent")
    for dev in system.devices.values():
        g.node(f"dev:{dev.name}", f"{dev.name}\n{dev.kind.replace('_', ' ')}", "device")
    for sub in system.subsystems():
        own = f"agent:{sub.agent}"
        for buf in sub.outputs.values():
            if buf.peer_is_device:
                g.edge(own, f"dev:{buf.peer}")
            elif inter_agent(sub, buf):
                fields = ", ".join(field_line(f) for f in buf.fields.values())
                text = f"{sub.name}.{buf.name} → {buf.peer}.{buf.peer_buffer}\n{fields}"
                g.edge(own, f"agent:{buf.peer_agent}", text, kind="link")
        for buf in sub.inputs.values():
            if buf.peer_is_device:
                g.edge(f"dev:{buf.peer}", own)
    return g.build()


def _subsystem_cluster(g: GraphBuilder, sub: ir.Subsystem, parent: str) -> None:
    key = sub.key
    cluster = g.cluster(f"sub:{key}", f"{sub.name}: {sub.title}", "subsystem", parent)
    core = g.node(f"sub:{key}.core", f"{sub.name}\nΔt = {sub.period_ms} ms", "subsystem",
                  cluster=cluster)
    if sub.memory:
        lines = ["memory", *(field_line(f) for f in sub.memory.values())]
        memory = g.node(f"mem:{key}", "\n".join(lines), "memory", cluster=cluster,
                        extension=any(f.extension for f in sub.memory.values()))
        g.edge(core, memory, kind="memory")
    for buf in (*sub.inputs.values(), *sub.outputs.values()):
        node = g.node(f"buf:{key}.{buf.name}", buffer_label(buf), "buffer", cluster=cluster,
                      extension=_buffer_is_extension(buf))
        if buf.direction == "in":
            g.edge(node, core)
        else:
            g.edge(core, node)


def _buffer_edges(g: GraphBuilder, sub: ir.Subsystem) -> None:
    """Output buffer → peer input buffer or real effector; real device → input buffer."""
    for buf in sub.outputs.values():
        own = f"buf:{sub.key}.{buf.name}"
        peer = f"dev:{buf.peer}" if buf.peer_is_device else f"buf:{buf.peer_key}.{buf.peer_buffer}"
        if g.has(peer):
            g.edge(own, peer, kind="link" if inter_agent(sub, buf) else "data")
    for buf in sub.inputs.values():
        if buf.peer_is_device and g.has(f"dev:{buf.peer}"):
            g.edge(f"dev:{buf.peer}", f"buf:{sub.key}.{buf.name}")


def never(node: Predicate) -> bool:
    """Whether a bound condition is the constant false (a behaviour that never ends)."""
    return isinstance(node, Lit) and node.value is False


def behaviour_label(b: ir.Behaviour) -> str:
    ending = "never ends" if never(b.terminal) else f"terminal: {to_unicode(b.terminal)}"
    return f"{b.name}\n{ending}"


def fsm_graph(sub: ir.Subsystem) -> Graph:
    """The subsystem's FSM: start → selection → behaviour (initial) → selection (terminal)."""
    g = GraphBuilder(f"fsm_{sub.key}", f"{sub.key}: FSM of the {sub.title}", "TB")
    if not sub.behaviours:
        g.node("fsm:none", f"no behaviour of {sub.key} was built\n(see the errors)", "note")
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
