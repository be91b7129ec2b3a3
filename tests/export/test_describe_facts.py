"""The formal description shows each subsystem the checker's facts about it, and only those."""

from __future__ import annotations

from export_paths import ROOT

from redcube.export.docs import render
from redcube.spec import ir
from redcube.spec.load import check_spec

COUNTER = ROOT / "specs" / "examples" / "counter.yaml"


def _checked_line(text: str, heading: str) -> str:
    """The 'Checked:' paragraph of the FSM section under `heading`."""
    section = text[text.index(heading):]
    return next(line for line in section.splitlines() if line.startswith("**Checked**"))


def test_a_subsystem_named_time_gets_its_own_proofs_not_the_time_facts(tmp_path) -> None:
    spec = tmp_path / "counter.yaml"
    spec.write_text(COUNTER.read_text(encoding="utf-8").replace("ticker", "time"),
                    encoding="utf-8")
    result = check_spec(spec)
    assert result.ok, result.diagnostics
    assert result.system is not None
    facts = result.system.facts
    assert ir.Fact("Tick is its only behaviour and runs forever", "time") in facts
    assert any(f.subsystem is None and str(f).startswith("time: base step") for f in facts)
    text = render(result.system, result.diagnostics, "md", source="counter.yaml",
                  figures_dir="f")
    checked = _checked_line(text, "## 2.2 `time`")
    assert checked == ("**Checked**: initial conditions of Tick are mutually exclusive and "
                       "exhaustive (proven: they read nothing); Tick is its only behaviour and "
                       "runs forever.")
    assert "base step" not in text[text.index("## 2.2 `time`"):text.index("Time steps")]
