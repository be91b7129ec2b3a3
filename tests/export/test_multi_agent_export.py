"""Diagrams and the formal description of a system of two agents: agents as clusters,
inter-agent buffers as links between them, the system view, and files named by key."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from export_paths import ROOT
from mermaid_rules import check
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.export.diagrams import diagrams, render_text
from redcube.export.views import structure_graph, system_graph
from redcube.spec.load import load_spec

TWO = ROOT / "tests" / "spec" / "good" / "two_counters.yaml"
TRAFFIC = ROOT / "specs" / "examples" / "traffic_light.yaml"


@pytest.fixture(scope="module")
def two():
    return load_spec(TWO)


def test_structure_draws_each_agent_as_a_cluster_and_links_them(two) -> None:
    g = structure_graph(two)
    agents = [c for c in g.clusters if c.kind == "agent"]
    assert [c.id for c in agents] == ["agent:a1", "agent:a2"]
    inner = {a.id: [c.id for c in a.clusters] for a in agents}
    assert inner == {"agent:a1": ["sub:a1.c", "sub:a1.ticker"],
                     "agent:a2": ["sub:a2.c", "sub:a2.show"]}
    links = [(e.source, e.target) for e in g.edges if e.kind == "link"]
    assert links == [("buf:a1.c.out_x", "buf:a2.c.in_x"), ("buf:a2.c.out_x", "buf:a1.c.in_x")]
    data = {(e.source, e.target) for e in g.edges if e.kind == "data"}
    assert ("buf:a1.ticker.y_c", "buf:a1.c.x_ticks") in data  # inside an agent: plain data
    assert ("buf:a2.show.lamp_cmd", "dev:lamp") in data


def test_the_system_view_has_the_agents_their_links_and_devices(two) -> None:
    g = system_graph(two)
    assert [n.id for n in g.nodes] == ["agent:a1", "agent:a2", "dev:lamp"]
    assert "c: control subsystem, Δt = 20 ms" in g.node("agent:a1").label
    edges = [(e.source, e.target, e.kind, e.label) for e in g.edges]
    assert edges == [
        ("agent:a1", "agent:a2", "link", "c.out_x → c.in_x\nn: int"),
        ("agent:a2", "agent:a1", "link", "c.out_x → c.in_x\nn: int"),
        ("agent:a2", "dev:lamp", "data", ""),
    ]


def test_diagram_files_are_named_by_key_and_the_system_view_only_with_several_agents(two) -> None:
    names = [d.name for d in diagrams(two)]
    assert names == ["structure", "system", "fsm_a1.c", "fsm_a1.ticker", "fsm_a2.c",
                     "fsm_a2.show", "dfd_a1.c_Send", "dfd_a1.c_Take", "dfd_a1.ticker_Tick",
                     "dfd_a2.c_Answer", "dfd_a2.show_Show"]
    assert len(set(names)) == len(names)
    fsm = next(d for d in diagrams(two) if d.name == "fsm_a2.c")
    assert fsm.graph.title == "a2.c: FSM of the control subsystem" and fsm.subsystem == "a2.c"
    single = [d.name for d in diagrams(load_spec(TRAFFIC))]
    assert "system" not in single and not any("." in n for n in single)


@pytest.mark.parametrize("view", ["structure", "system"])
def test_the_multi_agent_views_are_valid_mermaid(two, view: str) -> None:
    d = next(d for d in diagrams(two) if d.name == view)
    text = render_text(d, "mermaid")
    assert check(text) == []
    if view == "system":
        assert 'n_agent_a1 ==>|"c.out_x → c.in_x<br>n: int"| n_agent_a2' in text


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed")
@pytest.mark.parametrize("view", ["structure", "system"])
def test_graphviz_reads_the_multi_agent_views(two, view: str, tmp_path: Path) -> None:
    d = next(d for d in diagrams(two) if d.name == view)
    src = tmp_path / "g.dot"
    src.write_text(render_text(d, "dot"), encoding="utf-8")
    run = subprocess.run(["dot", "-Tsvg", str(src)], capture_output=True, text=True,
                         timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    assert "<svg" in run.stdout


def test_diagram_cli_writes_every_view_of_both_agents(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["diagram", str(TWO), "-o", str(tmp_path), "-f", "mermaid"])
    assert result.exit_code == 0, result.output
    for name in ("system.mmd", "fsm_a1.c.mmd", "fsm_a2.c.mmd", "dfd_a2.c_Answer.mmd"):
        assert (tmp_path / name).is_file()
    result = CliRunner().invoke(app, ["diagram", str(TWO), "-o", str(tmp_path / "s"),
                                      "--view", "system"])
    assert result.exit_code == 0, result.output
    assert result.output.split() == [str(tmp_path / "s" / "system.dot")]


def _headings(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("#")]


def test_the_description_has_the_system_and_its_links_then_each_agent(two) -> None:
    from redcube.export.docs import render

    text = render(two, [], "md", source="two_counters.yaml", figures_dir="f")
    heads = _headings(text)
    order = ["## 2 Structure", "### Inter-agent buffers", "## 2.1 Agent `a1`",
             "### 2.1.1 `a1.c`: control subsystem", "#### 2.1.1.1 Internal memory and buffers",
             "##### Behaviour `Send`", "### 2.1.2 `a1.ticker`: virtual receptor",
             "## 2.2 Agent `a2`", "### 2.2.1 `a2.c`: control subsystem",
             "### 2.2.2 `a2.show`: virtual effector", "## 2.3 Time steps"]
    assert [h for h in heads if h in order] == order
    assert "| `a1.c.out_x` | `a2.c.in_x` | n: int | the count a1 sends |" in text
    assert "| `a2.c.out_x` | `a1.c.in_x` | n: int |" in text
    assert "**Inter-agent input buffer** `in_x` from `a2.c.out_x`: the count a2 sends back." in text
    assert "**Input buffer** `x_ticks` from `ticker.y_c`." in text
    assert "**Figure 1.** The agents, the devices each binds, and the inter-agent buffers" in text
    for stem in ("system", "structure", "fsm_a1.c", "fsm_a2.c", "dfd_a2.c_Answer"):
        assert f"(f/{stem}.dot)" in text
    assert "a2.c has 2 behaviours: Idle, Answer." in text
    assert "| `a2.c` | $\\mathit{a2.c}$ | control subsystem | 40 ms |" in text


def test_a_single_agent_description_keeps_its_flat_numbering() -> None:
    from redcube.export.docs import render

    text = render(load_spec(TRAFFIC), [], "md", source="t.yaml", figures_dir="f")
    assert "Inter-agent" not in text and "## 2.1 Agent" not in text
    assert "## 2.1 `controller`" in "\n".join(_headings(text))


def test_the_latex_description_of_two_agents(two, tmp_path: Path) -> None:
    out = tmp_path / "two.tex"
    result = CliRunner().invoke(app, ["docs", str(TWO), "--format", "latex", "-o", str(out)])
    assert result.exit_code == 0, result.output
    tex = out.read_text(encoding="utf-8")
    assert "\\section*{2.1 Agent \\texttt{a1}}" in tex
    assert "\\subsection*{Inter-agent buffers}" in tex and "out\\_x" in tex
    if shutil.which("pdflatex"):
        run = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", out.name],
                             cwd=tmp_path, capture_output=True, text=True, timeout=300,
                             check=False)
        assert run.returncode == 0, run.stdout[-2000:]


def test_the_system_view_shown_in_the_docs_is_what_diagram_writes() -> None:
    import re

    doc = (ROOT / "docs" / "diagrams.md").read_text(encoding="utf-8")
    shown = re.search(r"token-ring example, as Mermaid:.*?```mermaid\n(.*?)```", doc, re.S)
    assert shown is not None
    ring = load_spec(ROOT / "specs" / "examples" / "token_ring.yaml")
    view = next(d for d in diagrams(ring) if d.name == "system")
    assert shown.group(1) == render_text(view, "mermaid")


def test_the_system_view_of_one_agent_is_a_warning_not_a_file(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["diagram", str(TRAFFIC), "-o", str(tmp_path),
                                      "--view", "system"])
    assert result.exit_code == 0, result.output
    assert "warning: the system view is drawn only for a system of several agents" in result.output
    assert list(tmp_path.iterdir()) == []
