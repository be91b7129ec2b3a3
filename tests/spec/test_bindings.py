"""Binding `module:function` to transition blocks: what resolves, what is refused, and when."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

from redcube.agents.a1 import control
from redcube.spec import bindings
from redcube.spec.bindings import BindingError, resolve_binding


def test_redcube_block_resolves() -> None:
    fn, decl = resolve_binding("redcube.agents.a1.control:regulator", None)
    assert fn is control.regulator
    assert decl.name == "regulator"
    assert {"max_step_m", "max_step_rad", "tolerance_m", "tolerance_rad"} <= set(decl.params)


@pytest.mark.parametrize("call", ["os:system", "subprocess:run", "this:s", "builtins:eval"])
def test_other_modules_are_refused_before_import(
    call: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    imported: list[str] = []
    real = importlib.import_module
    monkeypatch.setattr(
        bindings.importlib,
        "import_module",
        lambda name, *a: imported.append(name) or real(name, *a),
    )
    was_loaded = "this" in sys.modules
    with pytest.raises(BindingError) as info:
        resolve_binding(call, tmp_path)
    assert info.value.message == f"module '{call.split(':')[0]}' is not a block module"
    assert imported == []
    assert ("this" in sys.modules) == was_loaded  # importing `this` would print the Zen


def test_a_plain_redcube_function_is_refused() -> None:
    with pytest.raises(BindingError, match="is not a transition block"):
        resolve_binding("redcube.agents.a1.control:is_zero_motion", None)


def test_a_private_function_is_refused() -> None:
    with pytest.raises(BindingError, match="names a private function"):
        resolve_binding("redcube.agents.a1.control:_hidden", None)


def test_unresolved_function_suggests_a_block() -> None:
    with pytest.raises(BindingError) as info:
        resolve_binding("redcube.agents.a1.control:pose_eror", None)
    assert info.value.hint == "did you mean 'redcube.agents.a1.control:pose_error'?"


def test_missing_redcube_module() -> None:
    with pytest.raises(BindingError, match="no module 'redcube.agents.a1.nothing'"):
        resolve_binding("redcube.agents.a1.nothing:f", None)


def test_a_redcube_module_that_fails_to_import_is_reported(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(name: str, *args: object) -> None:
        raise SyntaxError("invalid syntax (half_written.py, line 3)")

    monkeypatch.setattr(bindings.importlib, "import_module", broken)
    with pytest.raises(
        BindingError, match="importing block module 'redcube.half_written' failed: SyntaxError"
    ):
        resolve_binding("redcube.half_written:f", None)


def test_a_missing_dependency_is_not_reported_as_a_missing_module(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def needs(name: str, *args: object) -> None:
        raise ModuleNotFoundError("No module named 'somedep'", name="somedep")

    monkeypatch.setattr(bindings.importlib, "import_module", needs)
    with pytest.raises(BindingError, match="importing block module 'redcube.x' failed"):
        resolve_binding("redcube.x:f", None)


BLOCK_FILE = """
from redcube.blocks import transition_block

@transition_block(reads={"x": "float"}, writes={"y": "float"})
def double(x):
    return {"y": 2 * x}

def plain(x):
    return x
"""


def test_local_files_beside_the_spec(tmp_path: Path) -> None:
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "mine.py").write_text(BLOCK_FILE)
    fn, decl = resolve_binding("pkg.mine:double", tmp_path)
    assert fn(x=2.0) == {"y": 4.0} and decl.name == "double"
    with pytest.raises(BindingError, match="is not a transition block"):
        resolve_binding("pkg.mine:plain", tmp_path)


def test_a_local_file_that_fails_to_import_is_reported(tmp_path: Path) -> None:
    (tmp_path / "bad.py").write_text("raise RuntimeError('no')\n")
    with pytest.raises(BindingError, match="importing block module 'bad' failed: no"):
        resolve_binding("bad:f", tmp_path)


@pytest.mark.parametrize("call", ["", "nocolon", "a:b:c", "a/b:c", "..x:f", "a.:f", "x:1f"])
def test_malformed_bindings(call: str) -> None:
    with pytest.raises(BindingError, match="is not of the form package.module:function"):
        resolve_binding(call, None)
