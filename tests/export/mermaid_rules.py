"""A strict checker of the Mermaid flowchart subset that redcube writes.

Mermaid's own parser needs a browser-like JavaScript environment; this checks, line by
line, every rule of that subset the renderer relies on, so a broken rule fails a plain
test run. (`test_mermaid.py` also runs Mermaid's parser when it is installed.)
"""

from __future__ import annotations

import json
import re

RESERVED = {"end", "subgraph", "graph", "flowchart", "class", "classDef", "click", "style",
            "linkStyle", "default", "direction"}
ID = r"[nc]_[A-Za-z0-9_]*"
LABEL = r'"([^"\n]*)"'
SHAPES = [(r"\(", r"\)"), (r"\[\[", r"\]\]"), (r"\[", r"\]"), (r"\[\(", r"\)\]"), (r"\{", r"\}"),
          (r"\(\(", r"\)\)"), (r"\(\[", r"\]\)"), (r">", r"\]")]
NODE = re.compile(rf"^({ID})(?:" + "|".join(f"{o}{LABEL}{c}" for o, c in SHAPES) + r")$")
EDGE = re.compile(rf"^({ID}) (-->|==>|-\.->|<-->)(?:\|{LABEL}\|)? ({ID})$")
SUBGRAPH = re.compile(rf"^subgraph ({ID}) \[{LABEL}\]$")
CLASSDEF = re.compile(r"^classDef ([a-z_]+) [a-z-]+:[^;\s]+(?:,[a-z-]+:[^;,]+)*$")
CLASS = re.compile(rf"^class ({ID}(?:,{ID})*) ([a-z_]+)$")
ENTITY = re.compile(r"#(?:[a-z]+|\d+);")


def label_problems(text: str) -> list[str]:
    """What is wrong with the inside of a quoted label."""
    out = []
    rest = ENTITY.sub("", text)
    if "#" in rest:
        out.append(f"raw '#' in label {text!r}")
    rest = rest.replace("<br>", "")
    for ch in "<>`\"":
        if ch in rest:
            out.append(f"raw {ch!r} in label {text!r}")
    return out


def _labels(line: str) -> list[str]:
    """Labels cannot hold '"', so every quoted run of a matched line is one."""
    return re.findall(r'"([^"]*)"', line)


def _classify(line: str) -> tuple[str, re.Match[str]] | None:
    for pattern, kind in ((SUBGRAPH, "subgraph"), (NODE, "node"), (EDGE, "edge"),
                          (CLASSDEF, "classdef"), (CLASS, "class")):
        m = pattern.match(line)
        if m:
            return kind, m
    return None


def check(text: str) -> list[str]:
    """Every broken rule in a whole flowchart text ([] when it is fine)."""
    lines = text.rstrip("\n").split("\n")
    problems: list[str] = []
    if lines[:1] != ["---"] or lines[2:3] != ["---"] or not lines[1].startswith("title: "):
        return ["no front matter with a title"]
    json.loads(lines[1][len("title: "):])
    if lines[3] not in ("flowchart LR", "flowchart TB"):
        problems.append(f"bad header {lines[3]!r}")
    nodes: set[str] = set()
    subgraphs: set[str] = set()
    edges: list[tuple[str, str]] = []
    depth = 0
    for raw in lines[4:]:
        line = raw.strip()
        if line == "end":
            depth -= 1
            continue
        found = _classify(line)
        if found is None:
            problems.append(f"unrecognised line {line!r}")
            continue
        kind, m = found
        if kind in ("subgraph", "node", "edge"):
            for lab in _labels(line):
                problems += label_problems(lab)
        if kind == "subgraph":
            depth += 1
            if m.group(1) in subgraphs | nodes:
                problems.append(f"id {m.group(1)} used twice")
            subgraphs.add(m.group(1))
        elif kind == "node":
            if m.group(1) in nodes | subgraphs:
                problems.append(f"id {m.group(1)} used twice")
            nodes.add(m.group(1))
        elif kind == "edge":
            edges.append((m.group(1), m.group(m.lastindex or 0)))
    if depth != 0:
        problems.append("unbalanced subgraph/end")
    for a, b in edges:
        for end in (a, b):
            if end not in nodes:
                problems.append(f"edge end {end} is not a node")
    for ident in nodes | subgraphs:
        if ident in RESERVED:
            problems.append(f"reserved id {ident}")
    return problems
