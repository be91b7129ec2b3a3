"""Rendering a neutral Graph to Graphviz DOT text.

Every id and label is written as a double-quoted DOT string. Inside one, DOT's lexer
treats only `\\"` specially, but the label renderer then reads `\\n`, `\\l`, `\\N`, `\\G`…
as escapes; so a backslash is doubled, a quote is escaped, and a newline becomes `\\n`
(or `\\l`, left-justified, for the field lists of buffers and memory). No HTML-like labels
are used, so `<`, `>` and `&` need nothing.
"""

from __future__ import annotations

from redcube.export.graph import Cluster, Edge, Graph, Node

FONT = "Helvetica"
EXTENSION_COLOR = "#b05000"

_NODE_STYLE: dict[str, dict[str, str]] = {
    "subsystem": {"shape": "box", "style": "rounded,filled", "fillcolor": "#dbe7f4"},
    "agent": {"shape": "box", "style": "rounded,filled,bold", "fillcolor": "#c9dcef"},
    "device": {"shape": "box3d", "style": "filled", "fillcolor": "#e8e8e8"},
    "buffer": {"shape": "box", "style": "filled", "fillcolor": "#fff3c4"},
    "memory": {"shape": "cylinder", "style": "filled", "fillcolor": "#e3f1df"},
    "behaviour": {"shape": "box", "style": "rounded,filled", "fillcolor": "#dbe7f4"},
    "selection": {"shape": "diamond", "style": "filled", "fillcolor": "#f4f4f4"},
    "start": {"shape": "point", "width": "0.15"},
    "block": {"shape": "box", "style": "filled", "fillcolor": "#ffffff"},
    "field": {"shape": "box", "style": "rounded,filled", "fillcolor": "#fff3c4", "fontsize": "10"},
    "value": {"shape": "note", "fontsize": "10"},
    "note": {"shape": "note", "style": "filled", "fillcolor": "#fbe3e3"},
}
_LEFT_JUSTIFIED = {"buffer", "device"}
_EDGE_STYLE: dict[str, dict[str, str]] = {
    "data": {},
    "link": {"penwidth": "2", "color": "#2a5a8a"},
    "select": {"penwidth": "1.4"},
    "end": {"style": "dashed"},
    "start": {},
    "memory": {"dir": "both", "arrowsize": "0.7"},
}


def quote(text: str, newline: str = "\\n") -> str:
    """A DOT double-quoted string holding `text` literally (newlines as `newline`)."""
    body = text.replace("\\", "\\\\").replace('"', '\\"')
    body = body.replace("\r\n", "\n").replace("\r", "\n").replace("\n", newline)
    return f'"{body}"'


def _attrs(attrs: dict[str, str]) -> str:
    return ", ".join(f"{k}={quote(v)}" for k, v in attrs.items())


def _node_line(node: Node) -> str:
    attrs = dict(_NODE_STYLE[node.kind])
    if node.kind in _LEFT_JUSTIFIED and "\n" in node.label:
        label = quote(node.label + "\n", "\\l")
    else:
        label = quote(node.label)
    if node.extension:
        attrs["style"] = ",".join(filter(None, [attrs.get("style", ""), "dashed"]))
        attrs["color"] = EXTENSION_COLOR
    rest = _attrs(attrs)
    return f"{quote(node.id)} [label={label}" + (f", {rest}" if rest else "") + "];"


def _edge_line(edge: Edge) -> str:
    attrs = dict(_EDGE_STYLE[edge.kind])
    if edge.label:
        attrs["label"] = edge.label
    text = f"{quote(edge.source)} -> {quote(edge.target)}"
    return text + (f" [{_attrs(attrs)}];" if attrs else ";")


def _cluster_lines(cluster: Cluster, nodes: dict[str, Node], depth: int) -> list[str]:
    pad = "  " * depth
    lines = [f"{pad}subgraph {quote('cluster_' + cluster.id)} {{",
             f"{pad}  label={quote(cluster.label)};",
             f'{pad}  style="rounded"; color="#7f8c99"; fontsize="11";']
    for node_id in cluster.nodes:
        lines.append(f"{pad}  {_node_line(nodes[node_id])}")
    for inner in cluster.clusters:
        lines += _cluster_lines(inner, nodes, depth + 1)
    lines.append(f"{pad}}}")
    return lines


def to_dot(graph: Graph) -> str:
    """The whole graph as DOT text, deterministic for a given Graph."""
    nodes = {n.id: n for n in graph.nodes}
    lines = [
        f"digraph {quote(graph.name)} {{",
        f"  graph [label={quote(graph.title)}, labelloc=\"t\", rankdir={quote(graph.direction)}, "
        f'fontname="{FONT}", fontsize="13", newrank="true"];',
        f'  node [fontname="{FONT}", fontsize="11"];',
        f'  edge [fontname="{FONT}", fontsize="10"];',
    ]
    for cluster in graph.clusters:
        lines += _cluster_lines(cluster, nodes, 1)
    clustered = graph.clustered()
    lines += [f"  {_node_line(n)}" for n in graph.nodes if n.id not in clustered]
    lines += [f"  {_edge_line(e)}" for e in graph.edges]
    lines.append("}")
    return "\n".join(lines) + "\n"
