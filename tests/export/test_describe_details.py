"""Details of the formal description: a part instantiated through a template that is itself
an instance is listed once; an infinite block parameter is ∞, not Python's 'inf'."""

from __future__ import annotations

import dataclasses
import math
import re

from export_paths import ROOT

from redcube.export import describe
from redcube.export.docs import render
from redcube.export.document import Span
from redcube.spec.load import check_spec

INSTANCES = ROOT / "tests" / "spec" / "good" / "instances.yaml"


def test_an_instance_whose_template_is_an_instance_is_listed_once(tmp_path) -> None:
    text = INSTANCES.read_text(encoding="utf-8").replace(
        "agents:\n  a1:\n    instance_of: relay\n    with: {peer: a2, lamp: L1}",
        "  relay_a1:\n    meaning: the relay of a1\n    params: {}\n    agent:\n"
        "      instance_of: relay\n      with: {peer: a2, lamp: L1}\n\n"
        "agents:\n  a1:\n    instance_of: relay_a1\n    with: {}")
    assert "relay_a1" in text
    (tmp_path / "i.yaml").write_text(text, encoding="utf-8")
    result = check_spec(tmp_path / "i.yaml")
    assert result.ok, result.diagnostics
    assert result.system is not None
    md = render(result.system, result.diagnostics, "md", source="i.yaml", figures_dir="f")
    listed = [line for line in md.splitlines() if line.startswith("- `a1`: ")]
    assert len(listed) == 1, listed
    assert listed[0].startswith("- `a1`: an instance of the agent template `relay_a1`")
    assert ("; its template's body is an instance of the agent template `relay` (defined at "
            "line 36 of `i.yaml`); `peer` = `a2`, `lamp` = `L1`") in listed[0]
    assert sum(line.startswith("- `a2`: ") for line in md.splitlines()) == 1


def test_an_infinite_block_parameter_is_infinity(a1) -> None:
    block = next(b for s in a1.system.subsystems() for beh in s.behaviours.values()
                 for tr in beh.transitions for b in tr.blocks if "stuck_after_s" in b.params)
    params = dict(block.params, stuck_after_s=math.inf, lo=-math.inf)
    item = describe._block_item(dataclasses.replace(block, params=params))
    shown = "".join(s.text for s in item if isinstance(s, Span))
    assert "inf" not in shown.replace("\\infty", "")
    tail = item[item.index(Span("; parameters ", "text")) + 1:]
    assert tail[-6:] == (
        Span("stall_m = 0.0003, empty_m = 0.002, lost_after_s = 1.0, x_max = 0.4, "
             "stuck_after_s = ", "code"),
        Span("\\infty", "math"), Span(", ", "text"), Span("lo = ", "code"),
        Span("-\\infty", "math"), Span(".", "text"))


def _listed_order() -> list[str]:
    """The sections docs/diagrams.md lists for the formal description, in its order."""
    doc = (ROOT / "docs" / "diagrams.md").read_text(encoding="utf-8")
    part = doc[doc.index("The formal description in the seed's order:"):]
    part = part[:part.index("A system of several agents")]
    return re.findall(r"^\d+\. \*\*(.+?)\*\*", part, flags=re.M)


HEADINGS = {  # what each listed section is in the generated Markdown
    "1 Assumptions": r"^## 1 Assumptions$",
    "2 Structure": r"^## 2 Structure$",
    "2.1, 2.2, …": r"^## 2\.1 `",
    "the time steps": r"^## 2\.\d+ Time steps$",
    "the safety properties": r"^## 2\.\d+ Safety properties$",
}


def test_the_sections_come_in_the_order_docs_diagrams_lists_them(traffic) -> None:
    listed = _listed_order()
    assert listed == list(HEADINGS)
    md = render(traffic.system, traffic.diagnostics, "md", source="t.yaml", figures_dir="f")
    at = [re.search(HEADINGS[name], md, flags=re.M) for name in listed]
    assert all(at), [n for n, m in zip(listed, at, strict=True) if not m]
    assert [m.start() for m in at] == sorted(m.start() for m in at)  # type: ignore[union-attr]
    structure = md[at[1].start():at[2].start()]  # type: ignore[union-attr]
    assert "Time steps" not in structure


def test_without_assumptions_the_description_starts_at_2_and_instances_are_in_2() -> None:
    result = check_spec(INSTANCES)
    assert result.system is not None and not result.system.assumptions
    md = render(result.system, result.diagnostics, "md", source="i.yaml", figures_dir="f")
    headings = [line for line in md.splitlines() if line.startswith("## ")]
    assert headings[0] == "## 2 Structure" and "## 1 Assumptions" not in md
    assert md.index("## 2 Structure") < md.index("### Instances") < md.index("## 2.1 ")
