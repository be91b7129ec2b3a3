"""The located YAML loader: positions, limits, and what it refuses."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.errors import Diagnostic, Location, SpecError, source_excerpt
from redcube.spec import source
from redcube.spec.load import check_spec
from redcube.spec.source import load_yaml, parse_yaml


def _only(text: str) -> Diagnostic:
    with pytest.raises(SpecError) as info:
        parse_yaml(text, "t.yaml")
    (d,) = info.value.diagnostics
    return d


def test_positions_of_keys_and_values() -> None:
    doc = parse_yaml("a:\n  b: [1, 2]\n  c: {d: x}\n", "t.yaml")
    assert doc.locate(("a", "b"), key=True) == Location("t.yaml", 2, 3)
    assert doc.locate(("a", "b")) == Location("t.yaml", 2, 6)
    assert doc.locate(("a", "b", 1)) == Location("t.yaml", 2, 10)
    assert doc.locate(("a", "c", "d")) == Location("t.yaml", 3, 10)
    # A path that does not exist falls back to its nearest parent.
    assert doc.locate(("a", "c", "nope", 3)) == Location("t.yaml", 3, 6)


def test_keys_are_taken_as_written() -> None:
    doc = parse_yaml("on: 1\nno: 2\n1.50: 3\nnull: 4\n", "t.yaml")
    assert list(doc.data) == ["on", "no", "1.50", "null"]


def test_only_true_and_false_are_booleans() -> None:
    doc = parse_yaml("a: [yes, no, on, off, y, n, true, False, TRUE]\n", "t.yaml")
    assert doc.data["a"] == ["yes", "no", "on", "off", "y", "n", True, False, True]


def test_crlf_and_bom_keep_line_numbers(tmp_path: Path) -> None:
    path = tmp_path / "crlf.yaml"
    path.write_bytes(b"\xef\xbb\xbfredcube: 1\r\nname: x\r\nname: y\r\n")
    with pytest.raises(SpecError) as info:
        load_yaml(path)
    (d,) = info.value.diagnostics
    assert (d.location.line, d.location.col) == (3, 1)
    assert source_excerpt(d.location) == "  name: y\n  ^"


def test_non_utf8_is_located_at_the_first_bad_byte(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"redcube: 1\nname: caf\xe9\n")
    with pytest.raises(SpecError) as info:
        load_yaml(path)
    assert info.value.diagnostics[0].location == Location(str(path), 2, 10)


def test_missing_file_and_directory(tmp_path: Path) -> None:
    assert "spec file not found" in check_spec(tmp_path / "nope.yaml").diagnostics[0].message
    assert "spec path is not a file" in check_spec(tmp_path).diagnostics[0].message


def test_node_limit_counts_while_reading(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(source, "MAX_NODES", 50)
    d = _only("a: [" + ", ".join(["1"] * 60) + "]\n")
    assert d.message == "document has more than 50 nodes"


def test_aliases_within_the_limit_are_expanded() -> None:
    doc = parse_yaml("a: &x {k: [1, 2]}\nb: *x\n", "t.yaml")
    assert doc.data == {"a": {"k": [1, 2]}, "b": {"k": [1, 2]}}


def test_deep_block_nesting_is_refused() -> None:
    text = "".join(" " * i + f"k{i}:\n" for i in range(150))
    d = _only(text)
    assert "nested more than 100 levels deep" in d.message


def test_deep_flow_nesting_is_refused_quickly() -> None:
    d = _only("a: " + "[" * 200_000 + "]" * 200_000)
    assert (d.location.line, d.location.col) == (1, 104)


def test_two_errors_in_one_file_are_both_reported() -> None:
    with pytest.raises(SpecError) as info:
        parse_yaml("a: 1\na: 2\nb: !!python/name:os.system x\n", "t.yaml")
    messages = [d.message for d in info.value.diagnostics]
    assert messages[0].startswith("duplicate key 'a'")
    assert messages[1] == "Python object tag '!!python/name:os.system' is refused"


def test_excerpt_replaces_control_characters(tmp_path: Path) -> None:
    path = tmp_path / "esc.yaml"
    path.write_text("name: \x1b[31mred\x07\n")
    excerpt = source_excerpt(Location(str(path), 1, 7))
    assert "\x1b" not in excerpt and "\x07" not in excerpt
    assert excerpt.startswith("  name: \ufffd[31mred\ufffd")


def test_many_pydantic_errors_are_all_located(tmp_path: Path) -> None:
    path = tmp_path / "two.yaml"
    path.write_text(
        "redcube: 1\nname: 3x\nagents:\n  a:\n    subsystems:\n      c:\n"
        "        kind: control\n        period_ms: 0\n        behaviours: {}\n"
    )
    got = {(d.location.line, d.location.col, d.message) for d in check_spec(path).diagnostics}
    assert (2, 7, "name: '3x' is not a name: letters, digits and _, not starting with a digit") in got
    assert (8, 20, "period_ms: must be more than 0, not 0") in got
    assert (
        9,
        21,
        "behaviours: Dictionary should have at least 1 item after validation, not 0",
    ) in got
