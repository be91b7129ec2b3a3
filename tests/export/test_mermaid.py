"""Mermaid text: the escaping and id rules, the subset checker, and Mermaid's own parser.

Mermaid's parser runs when the environment variable REDCUBE_MERMAID_NODE_MODULES names a
node_modules folder holding `mermaid` and `jsdom` (`npm install mermaid jsdom` in any
folder) and `node` is installed; otherwise that one test is skipped and the rules below,
which are what the renderer relies on, are still checked.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from mermaid_rules import check, label_problems

from redcube.export.diagrams import diagrams, render_text
from redcube.export.graph import GraphBuilder
from redcube.export.mermaid import label, to_mermaid

HERE = Path(__file__).resolve().parent
NASTY = ['say "hi"', "#quot; stays text", "a#b; #35;", "<b>bold?</b> & co", "`tick` start",
         "two\nlines", "[brackets] (parens) {braces} |pipe|", "end", "o-->x", "¬ ∧ ∨ ≥ →"]


@pytest.mark.parametrize(("text", "expected"), [
    ("plain", '"plain"'),
    ('a "quote"', '"a #quot;quote#quot;"'),
    ("#quot;", '"#35;quot;"'),
    ("a#1", '"a#35;1"'),
    ("<br>", '"#lt;br#gt;"'),
    ("R&D", '"R#amp;D"'),
    ("`x`", '"#96;x#96;"'),
    ("two\nlines", '"two<br>lines"'),
    ("[x] (y) {z} |w|", '"[x] (y) {z} |w|"'),
])
def test_label_escaping(text: str, expected: str) -> None:
    assert label(text) == expected
    assert label_problems(expected[1:-1]) == []


def _nasty_graph() -> str:
    g = GraphBuilder("nasty", 'title "with" quotes: and # marks')
    g.cluster("end", "subgraph named end", "agent")
    ids = ["class", "o-x", "a b", "a_b", "a.b", "1st", "graph", "x", "subgraph", "default"]
    for i, (node_id, text) in enumerate(zip(ids, NASTY, strict=True)):
        g.node(node_id, text, "block" if i % 2 else "buffer", cluster="end" if i < 4 else None)
    g.edge("class", "o-x", NASTY[0])
    g.edge("o-x", "a b", NASTY[6], kind="select")
    g.edge("a_b", "a.b", kind="end")
    g.edge("1st", "graph", NASTY[3], kind="memory")
    return to_mermaid(g.build())


def test_ids_are_safe_and_one_to_one() -> None:
    text = _nasty_graph()
    assert check(text) == []
    # 'a b', 'a_b' and 'a.b' all sanitise to a_b: they are kept apart
    defined = re.findall(r"^\s*(n_\w+)[\[({>]", text, flags=re.M)
    assert len(defined) == len(set(defined)) == len(NASTY)
    assert {"n_a_b", "n_a_b_2", "n_a_b_3"} <= set(defined)
    assert "subgraph c_end " in text


def test_checker_catches_what_the_renderer_avoids() -> None:
    good = _nasty_graph()
    assert check(good.replace("#quot;hi#quot;", '"hi"')) != []
    assert check(good.replace("#lt;b#gt;", "<b>")) != []
    assert check(good.replace("subgraph c_end", "subgraph end")) != []
    assert check(good + "  n_class --> n_missing\n") != []


def _all_texts(*results) -> dict[str, str]:
    return {f"{i}_{d.name}": render_text(d, "mermaid")
            for i, r in enumerate(results) for d in diagrams(r.system)}


def test_every_generated_file_follows_the_rules(traffic, a1) -> None:
    for name, text in _all_texts(traffic, a1).items():
        assert check(text) == [], name


MODULES = os.environ.get("REDCUBE_MERMAID_NODE_MODULES")


def _why_no_parser() -> str | None:
    if not MODULES:
        return ("Mermaid's parser is not installed: set REDCUBE_MERMAID_NODE_MODULES to a "
                "node_modules folder holding mermaid and jsdom (.ci/run does)")
    if shutil.which("node") is None:
        return "Mermaid's parser needs node, which is not installed"
    missing = [m for m in ("mermaid", "jsdom") if not (Path(MODULES) / m).is_dir()]
    if missing:
        return f"REDCUBE_MERMAID_NODE_MODULES={MODULES} holds no {' and no '.join(missing)}"
    return None


@pytest.mark.skipif(_why_no_parser() is not None, reason=str(_why_no_parser()))
def test_mermaid_parser_accepts_every_file(traffic, a1, tmp_path: Path) -> None:
    texts = _all_texts(traffic, a1) | {"nasty": _nasty_graph()}
    files = []
    for name, text in texts.items():
        path = tmp_path / f"{name}.mmd"
        path.write_text(text, encoding="utf-8")
        files.append(str(path))
    run = subprocess.run(["node", str(HERE / "mermaid_parse.mjs"), str(MODULES), *files],
                         capture_output=True, text=True, check=False, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.count("ok ") == len(files)
