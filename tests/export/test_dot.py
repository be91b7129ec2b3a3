"""DOT text: the quoting rules, and Graphviz's `dot` accepting every file redcube writes."""

from __future__ import annotations

import html
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from redcube.export.diagrams import diagrams, render_text
from redcube.export.dot import quote, to_dot
from redcube.export.graph import GraphBuilder

DOT = shutil.which("dot")
needs_dot = pytest.mark.skipif(DOT is None, reason="Graphviz's dot is not installed")
NASTY = ['say "hi"', "back\\slash", "two\nlines", "{braces} [brackets] <angle> & amp;",
         "¬new(x_r) ∧ STATUS = FREE", "\\n is not a newline", "trailing \\", "# % ; -> --"]


@pytest.mark.parametrize(("text", "expected"), [
    ("plain", '"plain"'),
    ('a "quote"', '"a \\"quote\\""'),
    ("back\\slash", '"back\\\\slash"'),
    ("two\nlines", '"two\\nlines"'),
    ("cr\r\nlf", '"cr\\nlf"'),
    ("trailing \\", '"trailing \\\\"'),
    ("¬ ∧ ∨", '"¬ ∧ ∨"'),
])
def test_quote(text: str, expected: str) -> None:
    assert quote(text) == expected


def test_left_justified_lines() -> None:
    assert quote("a\nb\n", "\\l") == '"a\\lb\\l"'


def _nasty_graph() -> str:
    g = GraphBuilder('nasty "graph"', 'title with "quotes" \\ and\nnewline')
    cluster = g.cluster('cluster "c"', "cluster\\label", "agent")
    for i, label in enumerate(NASTY):
        kind = "buffer" if i % 2 else "block"
        g.node(f'node "{i}"', label, kind, cluster=cluster if i < 3 else None)
    g.edge('node "0"', 'node "1"', NASTY[0])
    g.edge('node "1"', 'node "2"', NASTY[2], kind="end")
    return to_dot(g.build())


@needs_dot
def test_dot_draws_nasty_labels_literally() -> None:
    run = subprocess.run([DOT, "-Tsvg"], input=_nasty_graph(), capture_output=True, text=True,
                         check=False, timeout=60)
    assert run.returncode == 0, run.stderr
    drawn = {html.unescape(t) for t in re.findall(r"<text[^>]*>([^<]*)</text>", run.stdout)}
    for label in NASTY:
        for line in label.split("\n"):
            assert line.strip() in {t.strip() for t in drawn}, line


def _check_with_dot(texts: dict[str, str], tmp_path: Path) -> None:
    """Every text through `dot -Tsvg`, without errors or warnings."""
    for name, text in texts.items():
        path = tmp_path / f"{name}.dot"
        path.write_text(text, encoding="utf-8")
        run = subprocess.run([DOT, "-Tsvg", str(path), "-o", str(path.with_suffix(".svg"))],
                             capture_output=True, text=True, check=False, timeout=60)
        assert run.returncode == 0, f"{name}: {run.stderr}"
        assert "Warning" not in run.stderr, f"{name}: {run.stderr}"


@needs_dot
def test_dot_accepts_every_traffic_light_diagram(traffic, tmp_path: Path) -> None:
    texts = {d.name: render_text(d, "dot") for d in diagrams(traffic.system)}
    assert len(texts) == 1 + 3 + 6
    _check_with_dot(texts, tmp_path)


@needs_dot
def test_dot_accepts_every_agent_a1_diagram(a1, tmp_path: Path) -> None:
    items = diagrams(a1.system)
    names = [d.name for d in items]
    assert names[:4] == ["structure", "fsm_c1", "fsm_e1_1", "fsm_r1_1"]
    assert {"dfd_c1_Pick", "dfd_c1_Place"} <= set(names)
    _check_with_dot({d.name: render_text(d, "dot") for d in items}, tmp_path)


def test_dot_text_is_deterministic(traffic) -> None:
    first = [render_text(d, "dot") for d in diagrams(traffic.system)]
    second = [render_text(d, "dot") for d in diagrams(traffic.system)]
    assert first == second
