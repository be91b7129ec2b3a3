"""The formal description's formulas name what they read: a buffer's field with its buffer,
a subsystem of several agents with its agent."""

from __future__ import annotations

import dataclasses

from export_paths import ROOT

from redcube.export import formulas as fx
from redcube.export.docs import render
from redcube.spec.load import load_spec

COUNTER = ROOT / "specs" / "examples" / "counter.yaml"
TWO = ROOT / "tests" / "spec" / "good" / "two_counters.yaml"


def test_a_buffer_field_in_a_condition_is_written_with_its_buffer(a1) -> None:
    e = a1.system.subsystem("e1_1")
    move = e.behaviours["Move"]
    assert fx.condition(move.terminal, fx.symbols(e)) == "\\mathit{steps} \\geq {}^{e}x_{c}.n_d"
    text = render(a1.system, a1.diagnostics, "md", source="a1.yaml", figures_dir="f")
    assert "which writes only when $\\mathit{steps} \\geq {}^{e}x_{c}.n_d$." in text


def test_a_field_without_a_symbol_is_its_buffer_dot_its_name() -> None:
    system = load_spec(COUNTER)
    c = system.subsystem("c")
    table = fx.symbols(c)
    assert table["x_t.count"] == "\\mathit{x\\_t}.\\mathit{count}"
    assert table["seen"] == "\\mathit{seen}"  # memory: the name alone
    read = next(tr for tr in c.behaviours["Read"].transitions if tr.target == "memory")
    assert "\\mathit{seen} &= \\mathit{x\\_t}.\\mathit{count}" in fx.assignments_formula(
        c, read, table)


def test_two_agents_subsystems_of_one_name_have_symbols_of_their_own() -> None:
    system = load_spec(TWO)
    a1c, a2c = system.subsystem("a1.c"), system.subsystem("a2.c")
    assert fx.subsystem_symbol(a1c) != fx.subsystem_symbol(a2c)
    assert fx.subsystem_symbol(a1c) == "\\mathit{a1.c}"
    text = render(system, [], "md", source="two.yaml", figures_dir="f")
    assert "{}^{\\mathit{a1.c}}f^{\\sigma}" in text and "{}^{\\mathit{a2.c}}f^{\\sigma}" in text
    assert "{}^{\\mathit{c}}f" not in text


def test_a_declared_symbol_of_several_agents_subsystem_is_qualified_by_its_agent() -> None:
    a2c = load_spec(TWO).subsystem("a2.c")
    assert fx.subsystem_symbol(dataclasses.replace(a2c, symbol="c_1")) == "\\mathit{a2}.c_1"
