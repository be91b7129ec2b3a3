"""The data-flow view of one behaviour's transition functions (the seed's figures 4–8, 11–17).

Sources on the left: the memory fields read (the memory *c^i* of this step), the input
buffer fields read, the built-ins. Each transition function is a cluster of its blocks and
of its target: the output buffer's fields, or the fields of the next memory (*c^{i+1}*).
Edges carry the data: a source or a block result into a block's port (labelled with the
port when it differs from the name read), and into a target field. Block results may flow
from one transition function of the behaviour to another, as in the seed's Pick, whose
memory function reuses the motion its effector function computed.
"""

from __future__ import annotations

from redcube.export.graph import Graph, GraphBuilder
from redcube.expr.bound import Ref
from redcube.expr.render import to_unicode
from redcube.spec import ir

MEMORY_IN = "src:memory"
BUILTINS = "src:builtins"


def block_label(block: ir.BlockUse) -> str:
    """The block's label (or id) over the function it calls."""
    function = block.call.rpartition(":")[2]
    head = block.label or block.id
    lines = [head] if head == function else [head, f"{function}()"]
    if block.extension:
        lines.append("(extension)")
    return "\n".join(lines)


def dfd_name(sub: ir.Subsystem, behaviour: ir.Behaviour) -> str:
    return f"dfd_{sub.key}_{behaviour.name}"


def target_title(tr: ir.Transition) -> str:
    head = "next memory" if tr.target == "memory" else f"output buffer {tr.target}"
    return head + (f", written when {to_unicode(tr.when)}" if tr.when is not None else "")


class _DfdBuilder:
    """One behaviour's DFD; remembers which block produced each local name."""

    def __init__(self, sub: ir.Subsystem, behaviour: ir.Behaviour) -> None:
        self.sub, self.behaviour = sub, behaviour
        self.g = GraphBuilder(dfd_name(sub, behaviour),
                              f"{sub.key}.{behaviour.name}: transition functions", "LR")
        self.producer: dict[str, str] = {}

    def build(self) -> Graph:
        for i, tr in enumerate(self.behaviour.transitions):
            self.transition(i, tr)
        return self.g.build()

    def source(self, ref: Ref) -> str:
        """The node a Ref reads from, created on first use."""
        g = self.g
        if ref.kind == "local":
            if ref.name in self.producer:
                return self.producer[ref.name]
            return g.node(f"local:{ref.name}", ref.name, "value")
        if ref.kind == "memory":
            g.cluster(MEMORY_IN, "memory", "memory")
            return g.node(f"src:mem.{ref.name}", ref.name, "memory", cluster=MEMORY_IN,
                          extension=bool(self.sub.memory[ref.name].extension))
        if ref.kind == "input":
            buf = self.sub.inputs[ref.name]
            cluster = g.cluster(f"src:in.{ref.name}", f"input buffer {ref.name}", "buffer")
            field = buf.fields.get(ref.field or "")
            return g.node(f"src:in.{ref.name}.{ref.field}", ref.field or ref.name, "field",
                          cluster=cluster, extension=bool(field and field.extension))
        g.cluster(BUILTINS, "built-in", "builtin")
        return g.node(f"src:builtin.{ref.name}", ref.name, "value", cluster=BUILTINS)

    def transition(self, index: int, tr: ir.Transition) -> None:
        g = self.g
        arrow = "memory" if tr.target == "memory" else tr.target
        cluster = g.cluster(f"tr:{index}", f"transition function → {arrow}", "transition")
        for block in tr.blocks:
            node = g.node(f"blk:{block.id}", block_label(block), "block", cluster=cluster,
                          extension=bool(block.extension))
            for port, ref in block.inputs.items():
                g.edge(self.source(ref), node, port_label(port, ref))
            for local in block.outputs.values():
                self.producer[local] = node
        self.target(index, tr, cluster)

    def target(self, index: int, tr: ir.Transition, parent: str) -> None:
        g = self.g
        cluster = g.cluster(f"dst:{index}", target_title(tr), "target", parent)
        fields = self.sub.memory if tr.target == "memory" else self.sub.outputs[tr.target].fields
        for name, source in tr.assigns.items():
            field = fields.get(name)
            kind = "memory" if tr.target == "memory" else "field"
            node = g.node(f"dst:{index}.{name}", name, kind, cluster=cluster,
                          extension=bool(field and field.extension))
            if isinstance(source, ir.Constant):
                const = g.node(f"const:{index}.{name}", constant_label(source), "value",
                               cluster=parent)
                g.edge(const, node)
                continue
            src = self.source(source)
            label = source.name if source.kind == "local" else ""
            g.edge(src, node, label if label != name else "")


def constant_label(c: ir.Constant) -> str:
    """A literal as the spec language writes it (YAML's True is the language's true)."""
    if isinstance(c.value, bool):
        return "true" if c.value else "false"
    return c.text


def port_label(port: str, ref: Ref) -> str:
    """A block result is named on its edge; a renamed read says which port it feeds."""
    read = ref.field if ref.kind == "input" and ref.field else ref.name
    if ref.kind == "local":
        return read if port == read else f"{read} as {port}"
    return "" if port == read else f"as {port}"


def dfd_graph(sub: ir.Subsystem, behaviour: ir.Behaviour) -> Graph:
    """The DFD of all transition functions of one behaviour."""
    return _DfdBuilder(sub, behaviour).build()
