"""Rendering a neutral Graph to a Mermaid flowchart, which common code hosts draw.

The rules relied on (each is tested, and checked against Mermaid's own parser where it is
installed):
- ids are `n_…` for nodes and `c_…` for subgraphs, letters, digits and `_` only, so no id is
  a keyword (`end`, `subgraph`, `class`…), none starts an edge with `o`/`x`, and a node and
  a subgraph never share one; each neutral id maps to one Mermaid id, deterministically;
- every label is a double-quoted string, in which `"` cannot appear: it is written as the
  entity `#quot;`, and `#` itself as `#35;` so that no text is read as an entity; `<`, `>`
  and `&` become `#lt;`, `#gt;`, `#amp;` (labels are HTML in the rendered SVG); a backtick
  becomes `#96;` (a leading one would start a Markdown string); a newline becomes `<br>`;
- edge labels use the `-->|"text"|` form, subgraph titles `subgraph id ["text"]`.
"""

from __future__ import annotations

import json
import re

from redcube.export.graph import Cluster, Edge, Graph, Node

_SHAPES: dict[str, tuple[str, str]] = {
    "subsystem": ("(", ")"),
    "agent": ("([", "])"),
    "device": ("[[", "]]"),
    "buffer": ("[", "]"),
    "memory": ("[(", ")]"),
    "behaviour": ("(", ")"),
    "selection": ("{", "}"),
    "start": ("((", "))"),
    "block": ("[", "]"),
    "field": ("([", "])"),
    "value": (">", "]"),
    "note": (">", "]"),
}
_ARROWS = {
    "data": "-->",
    "link": "==>",
    "select": "==>",
    "end": "-.->",
    "start": "-->",
    "memory": "<-->",
}
_CLASSES = {
    "k_subsystem": "fill:#dbe7f4,stroke:#4a6a8a",
    "k_agent": "fill:#c9dcef,stroke:#2a5a8a,stroke-width:2px",
    "k_device": "fill:#e8e8e8,stroke:#555555",
    "k_buffer": "fill:#fff3c4,stroke:#8a7a3a",
    "k_memory": "fill:#e3f1df,stroke:#4a7a4a",
    "k_behaviour": "fill:#dbe7f4,stroke:#4a6a8a",
    "k_field": "fill:#fff3c4,stroke:#8a7a3a",
    "k_note": "fill:#fbe3e3,stroke:#8a4a4a",
    "extension": "stroke:#b05000,stroke-width:2px,stroke-dasharray:5 5",
}
_ENTITIES = {"#": "#35;", '"': "#quot;", "<": "#lt;", ">": "#gt;", "&": "#amp;", "`": "#96;"}
_UNSAFE = re.compile(r"[^A-Za-z0-9_]")


def label(text: str) -> str:
    """`text` as a quoted Mermaid label (see the module docstring for the rules)."""
    body = "".join(_ENTITIES.get(ch, ch) for ch in text)
    body = body.replace("\r\n", "\n").replace("\r", "\n").replace("\n", "<br>")
    return f'"{body}"'


class _Ids:
    """Neutral id → Mermaid id, one to one, in order of first use."""

    def __init__(self) -> None:
        self._map: dict[str, str] = {}
        self._used: set[str] = set()

    def get(self, neutral: str, prefix: str) -> str:
        key = prefix + neutral
        if key not in self._map:
            base = prefix + _UNSAFE.sub("_", neutral)
            candidate, n = base, 2
            while candidate in self._used:
                candidate, n = f"{base}_{n}", n + 1
            self._map[key] = candidate
            self._used.add(candidate)
        return self._map[key]


def _node_line(node: Node, ids: _Ids) -> str:
    opening, closing = _SHAPES[node.kind]
    text = node.label if node.label else " "
    return f"{ids.get(node.id, 'n_')}{opening}{label(text)}{closing}"


def _edge_line(edge: Edge, ids: _Ids) -> str:
    arrow = _ARROWS[edge.kind]
    middle = f"{arrow}|{label(edge.label)}|" if edge.label else arrow
    return f"{ids.get(edge.source, 'n_')} {middle} {ids.get(edge.target, 'n_')}"


def _cluster_lines(cluster: Cluster, nodes: dict[str, Node], ids: _Ids, depth: int) -> list[str]:
    pad = "  " * depth
    lines = [f"{pad}subgraph {ids.get(cluster.id, 'c_')} [{label(cluster.label)}]"]
    lines += [f"{pad}  {_node_line(nodes[n], ids)}" for n in cluster.nodes]
    for inner in cluster.clusters:
        lines += _cluster_lines(inner, nodes, ids, depth + 1)
    lines.append(f"{pad}end")
    return lines


def _class_lines(graph: Graph, ids: _Ids) -> list[str]:
    members: dict[str, list[str]] = {name: [] for name in _CLASSES}
    for n in graph.nodes:
        if f"k_{n.kind}" in members:
            members[f"k_{n.kind}"].append(ids.get(n.id, "n_"))
        if n.extension:
            members["extension"].append(ids.get(n.id, "n_"))
    lines = []
    for name, style in _CLASSES.items():
        if members[name]:
            lines.append(f"  classDef {name} {style}")
            lines.append(f"  class {','.join(members[name])} {name}")
    return lines


def to_mermaid(graph: Graph) -> str:
    """The whole graph as a Mermaid flowchart with a front-matter title."""
    ids = _Ids()
    nodes = {n.id: n for n in graph.nodes}
    lines = ["---", f"title: {json.dumps(graph.title, ensure_ascii=False)}", "---",
             f"flowchart {graph.direction}"]
    for cluster in graph.clusters:
        lines += _cluster_lines(cluster, nodes, ids, 1)
    clustered = graph.clustered()
    lines += [f"  {_node_line(n, ids)}" for n in graph.nodes if n.id not in clustered]
    lines += [f"  {_edge_line(e, ids)}" for e in graph.edges]
    lines += _class_lines(graph, ids)
    return "\n".join(lines) + "\n"
