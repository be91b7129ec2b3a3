"""Details of the formal description: a part instantiated through a template that is itself
an instance is listed once; an infinite block parameter is ∞, not Python's 'inf'."""

from __future__ import annotations

import dataclasses
import math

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
