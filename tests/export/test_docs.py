"""The formal description: content, escaping, the committed docs/agent_a1.md, LaTeX builds."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from export_paths import AGENT_A1, ROOT, TRAFFIC_LIGHT

from redcube.export import diagrams as diagrams_module
from redcube.export import latex, markdown
from redcube.export.docs import figures_folder, render, spec_name, write_docs
from redcube.export.tables import length_text, value_text
from redcube.spec.load import check_spec

COMMITTED = ROOT / "docs" / "agent_a1.md"
REGENERATE = "redcube docs specs/agent_a1.yaml -o docs/agent_a1.md"
PDFLATEX = shutil.which("pdflatex")


def test_committed_agent_a1_description_is_up_to_date(a1) -> None:
    text = render(a1.system, a1.diagnostics, "md", source=spec_name(AGENT_A1, COMMITTED),
                  figures_dir=figures_folder(COMMITTED).name)
    assert COMMITTED.is_file(), f"docs/agent_a1.md is missing; run: {REGENERATE}"
    assert text == COMMITTED.read_text(encoding="utf-8"), (
        f"docs/agent_a1.md is out of date with specs/agent_a1.yaml; run: {REGENERATE}")


def test_the_description_follows_the_seed_order(traffic) -> None:
    text = render(traffic.system, traffic.diagnostics, "md", source="t.yaml", figures_dir="f")
    order = ["## 1 Assumptions", "## 2 Structure", "## 2.1 `controller`",
             "### 2.1.1 Internal memory and buffers", "### 2.1.2 FSM", "### 2.1.3 Transition",
             "## 2.2 `button`", "## 2.3 `lamps`", "## 2.4 Time steps"]
    positions = [text.index(h) for h in order]
    assert positions == sorted(positions)
    assert "**Figure 1.** The structure of the system" in text
    assert "[fsm_controller.dot](f/fsm_controller.dot)" in text
    assert "| `vehicle_speed_max` | the speed limit of the road (50 km/h) | 13.9 m/s | " \
           "`controller` | 100 ms | 1.39 m |" in text


def _extensions(system) -> list[str]:
    """The reason of everything in a system that says it extends the seed."""
    out = [f.extension for d in system.devices.values()
           for f in (*d.inputs.values(), *d.outputs.values())]
    for sub in system.subsystems():
        out += [f.extension for f in sub.memory.values()]
        for buf in (*sub.inputs.values(), *sub.outputs.values()):
            out += [buf.extension, *(f.extension for f in buf.fields.values())]
        for b in sub.behaviours.values():
            out.append(b.extension)
            for tr in b.transitions:
                out += [tr.extension, *(block.extension for block in tr.blocks)]
    return [e for e in out if e]


def test_the_description_marks_every_extension_with_its_reason(a1, traffic) -> None:
    for result in (a1, traffic):
        text = render(result.system, result.diagnostics, "md", source="s.yaml", figures_dir="f")
        reasons = _extensions(result.system)
        assert reasons
        for reason in reasons:
            assert f"**Extension:** {markdown.escape(reason.rstrip('.'))}." in text, reason


def test_conditions_and_functions_are_latex(traffic) -> None:
    text = render(traffic.system, [], "md", source="t.yaml", figures_dir="f")
    assert ("{}^{c}f^{\\sigma}_{\\mathrm{Start}} &\\triangleq \\varphi = \\mathrm{GREEN} \\land "
            "\\mathrm{new}({}^{c}x_{b}) \\land n_e \\geq n_{g,min}") in text
    assert "\\left[l_r,\\ l_a,\\ l_g\\right] = {}^{c,\\,\\mathit{y\\_l}}f_{\\mathrm{Cycle}}" in text
    assert "r = p \\land \\neg p_p" in text  # a block's own latex
    assert "The memory does not change: ${}^{e}c^{i+1} = {}^{e}c^{i}$." in text


def test_an_invalid_spec_is_described_after_its_errors(tmp_path: Path) -> None:
    spec = tmp_path / "broken.yaml"
    shutil.copytree(TRAFFIC_LIGHT.parent / "scenarios", tmp_path / "scenarios")
    spec.write_text(TRAFFIC_LIGHT.read_text().replace("traffic_light:interlock",
                                                      "traffic_light:no_such_block"))
    result = check_spec(spec)
    assert not result.ok and result.system is not None
    text = render(result.system, result.diagnostics, "md", source="broken.yaml", figures_dir="")
    assert "## Problems" in text and "**The spec has 2 errors**" in text
    line = next(
        n
        for n, row in enumerate(spec.read_text().splitlines(), start=1)
        if "no_such_block" in row
    )
    assert f"- `broken.yaml:{line}:27`: binding" in text and "no block 'no\\_such\\_block'" in text
    assert "#### Behaviour `Cycle`" in text  # the valid parts are still there
    assert "No behaviour of lamps checked; see the problems above." in text


@pytest.mark.parametrize(("value", "kind", "expected"), [
    (pin.SE3.Identity(), "pose", "identity"),
    (pin.SE3(pin.rpy.rpyToMatrix(np.pi, 0, 0), np.array([0.0, -0.55, 0.25])), "pose",
     "xyz [0, -0.55, 0.25] m, rpy [180, 0, 0]°"),
    (0.004, "float", "0.004"),
    (True, "bool", "true"),
    (None, "float", "—"),
    ("FREE", "enum", "FREE"),
])
def test_values_are_written_as_in_a_spec(value, kind: str, expected: str) -> None:
    assert value_text(value, kind) == expected


@pytest.mark.parametrize(("metres", "unit", "expected"), [
    (0.004, "m", "4 mm"), (0.001, "m", "1 mm"), (0.01, "m", "1 cm"), (1.39, "m", "1.39 m"),
    (2.0, "rad", "2 rad")])
def test_travel_lengths(metres: float, unit: str, expected: str) -> None:
    assert length_text(metres, unit) == expected


def test_markdown_escaping() -> None:
    assert markdown.escape("a_b*c|d$e<f>[g]#h`i~j\\") == (
        "a\\_b\\*c\\|d\\$e\\<f\\>\\[g\\]\\#h\\`i\\~j\\\\")
    cell = markdown.inline((markdown.Span("x|y", "code"), markdown.Span("a|b", "math")), True)
    assert cell == "`x\\|y`$a\\vert b$"
    assert markdown.span(markdown.Span("has `tick`", "code")) == "`` has `tick` ``"


def test_latex_escaping() -> None:
    assert latex.escape("50% of $5 & #1_x {y} ~ ^ \\") == (
        "50\\% of \\$5 \\& \\#1\\_x \\{y\\} \\textasciitilde{} \\textasciicircum{} "
        "\\textbackslash{}")
    assert latex.escape("a — b → c Θ 漢") == "a --- b \\ensuremath{\\rightarrow} c " \
                                             "\\ensuremath{\\Theta} ?"


def _pdflatex(tex: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([PDFLATEX, "-interaction=nonstopmode", "-halt-on-error", tex.name],
                          cwd=tex.parent, capture_output=True, text=True, check=False, timeout=120)


@pytest.mark.skipif(PDFLATEX is None, reason="pdflatex is not installed")
@pytest.mark.parametrize("with_graphviz", [True, False])
def test_latex_document_compiles(traffic, tmp_path: Path, monkeypatch, with_graphviz) -> None:
    if not with_graphviz:
        monkeypatch.setattr(diagrams_module, "dot_program", lambda: None)
    elif diagrams_module.dot_program() is None:
        pytest.skip("Graphviz's dot is not installed")
    out = tmp_path / "tl.tex"
    result = write_docs(traffic.system, traffic.diagnostics, TRAFFIC_LIGHT, out, "latex")
    assert bool(result.warnings) is not with_graphviz
    assert (tmp_path / "tl_figures" / "fsm_lamps.pdf").is_file() is with_graphviz
    run = _pdflatex(out)
    assert run.returncode == 0, run.stdout[-3000:]
    assert (tmp_path / "tl.pdf").stat().st_size > 10_000


def test_markdown_parses_as_intended(traffic) -> None:
    """Read back with a CommonMark parser (with tables): every table row has its header's
    cells, every figure is a mermaid fence, every display formula a math fence, and no
    spec text turned into emphasis or HTML."""
    from markdown_it import MarkdownIt

    text = render(traffic.system, [], "md", source="t.yaml", figures_dir="f")
    parser = MarkdownIt("commonmark").enable("table")
    tokens = parser.parse(text)
    widths, cells = [], 0
    for t in tokens:
        if t.type == "tr_open":
            cells = 0
        elif t.type in ("td_open", "th_open"):
            cells += 1
        elif t.type == "tr_close":
            widths.append(cells)
        elif t.type == "thead_open":
            widths.append(-1)
    groups = "".join("|" if w == -1 else f"{w}," for w in widths).split("|")[1:]
    assert all(len(set(g.strip(",").split(","))) == 1 for g in groups)
    fences = [t.info for t in tokens if t.type == "fence"]
    assert fences.count("mermaid") == 10 and set(fences) == {"mermaid", "math"}
    html = parser.render(text)
    assert "<em>" not in html.replace("<em>Block</em>", "")
    assert "<script" not in html and "RED_AMBER" in html


def test_the_safety_properties_are_described_with_their_meaning() -> None:
    result = check_spec(TRAFFIC_LIGHT)
    text = render(result.system, result.diagnostics, "md", source="t.yaml", figures_dir="")
    section = text[text.index("Safety properties") :]
    for p in result.system.properties:
        assert f"never `{p.text}`" in section or f"always `{p.text}`" in section
        assert p.meaning in section
    latex_text = render(result.system, result.diagnostics, "latex", source="t.yaml", figures_dir="")
    assert "Safety properties" in latex_text
