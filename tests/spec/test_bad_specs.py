"""The corpus of bad specs: each mistake gives its one located message, in the library and CLI."""

from __future__ import annotations

import time
import tracemalloc
from pathlib import Path

import pytest
from spec_corpus import BAD, WARN, Expect, corpus, expectations
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.errors import Diagnostic
from redcube.spec.load import check_spec
from redcube.spec.source import MAX_FILE_BYTES

BAD_FILES = corpus(BAD)
WARN_FILES = corpus(WARN)


def _matches(d: Diagnostic, e: Expect) -> bool:
    return (
        (d.location.line, d.location.col) == (e.line, e.col)
        and d.severity == e.severity
        and e.message in d.message
        and (e.hint is None or (d.hint is not None and e.hint in d.hint))
    )


def _check_expectations(path: Path) -> list[Diagnostic]:
    expected = expectations(path)
    assert expected, f"{path.name} has no '# expect:' line"
    result = check_spec(path)
    shown = "\n".join(d.render(with_excerpt=False) for d in result.diagnostics)
    for e in expected:
        assert any(_matches(d, e) for d in result.diagnostics), f"expected {e}\ngot:\n{shown}"
    n_errors = sum(e.severity == "error" for e in expected)
    assert len(result.errors) == n_errors, f"expected {n_errors} error(s), got:\n{shown}"
    assert all(d.location.file == str(path) for d in result.diagnostics)
    return result.diagnostics


def test_the_corpus_is_large_enough() -> None:
    assert len(BAD_FILES) >= 30
    assert len(WARN_FILES) >= 3


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_bad_spec_reports_its_mistake(path: Path) -> None:
    _check_expectations(path)
    assert not check_spec(path).ok


@pytest.mark.parametrize("path", WARN_FILES, ids=lambda p: p.stem)
def test_warning_spec_is_valid_but_warned(path: Path) -> None:
    diagnostics = _check_expectations(path)
    assert diagnostics and all(d.severity == "warning" for d in diagnostics)


def _cli(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, list(args))
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.output


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_bad_spec_through_the_cli(path: Path) -> None:
    code, output = _cli("validate", str(path))
    assert code == 1
    assert "Traceback" not in output
    for e in expectations(path):
        assert f"{path}:{e.line}:{e.col}: {e.severity}: " in output
        assert e.message in output
    assert f"{path}: invalid (" in output


@pytest.mark.parametrize("path", WARN_FILES, ids=lambda p: p.stem)
def test_warning_spec_through_the_cli(path: Path) -> None:
    code, output = _cli("validate", str(path))
    assert code == 0
    assert "Traceback" not in output
    for e in expectations(path):
        assert f"{path}:{e.line}:{e.col}: warning: {e.message}" in output
    assert f"{path}: valid:" in output


def test_all_bad_specs_at_once_list_every_error() -> None:
    code, output = _cli("validate", *map(str, BAD_FILES))
    assert code == 1
    assert output.count(": invalid (") == len(BAD_FILES)


def test_alias_bomb_is_refused_quickly_in_bounded_memory() -> None:
    tracemalloc.start()
    start = time.perf_counter()
    try:
        result = check_spec(BAD / "alias_bomb.yaml")
        elapsed = time.perf_counter() - start
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert elapsed < 2.0
    assert peak < 5 * 1024 * 1024  # it would expand to 490 million nodes
    assert "alias bomb" in result.diagnostics[0].message


def test_huge_file_is_refused_before_parsing(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("redcube: 1\nname: huge\ndescription: " + "x" * MAX_FILE_BYTES + "\n")
    start = time.perf_counter()
    result = check_spec(path)
    assert time.perf_counter() - start < 0.5
    (d,) = result.diagnostics
    assert d.location.line == 0  # the whole file, not a place in it
    assert f"spec files are limited to {MAX_FILE_BYTES} bytes" in d.message
    code, output = _cli("validate", str(path))
    assert code == 1 and "Traceback" not in output
    assert f"{path}: error: file is {path.stat().st_size} bytes" in output


def test_binary_excerpt_prints_no_control_characters() -> None:
    _, output = _cli("validate", str(BAD / "binary_garbage.yaml"))
    assert not any(c in output for c in "\x00\x1a\x1b\r")


HOSTILE = [p for p in BAD_FILES if p.stem.startswith("hostile_")]


def test_hostile_inputs_cover_every_class() -> None:
    assert len(HOSTILE) >= 15


@pytest.mark.parametrize("path", HOSTILE, ids=lambda p: p.stem)
@pytest.mark.parametrize("command", ["validate", "docs", "diagram", "run"])
def test_hostile_spec_is_refused_by_every_command_quickly(
    path: Path, command: str, tmp_path: Path
) -> None:
    args = [command, str(path)]
    if command == "diagram":
        args += ["--out", str(tmp_path / "out")]
    elif command == "docs":
        args += ["-o", str(tmp_path / "out.md")]
    start = time.perf_counter()
    code, output = _cli(*args)
    elapsed = time.perf_counter() - start
    assert code == 1 and "Traceback" not in output
    (e,) = expectations(path)
    assert f"{path}:{e.line}:{e.col}: error: {e.message}" in output
    assert elapsed < 10.0  # a generous bound: the checker must never hang


def test_user_text_is_printed_verbatim() -> None:
    path = BAD / "hostile_emoji_code.yaml"
    _, output = _cli("validate", str(path))
    line = next(row for row in output.splitlines() if ":warning:" in row)
    caret = output.splitlines()[output.splitlines().index(line) + 1]
    assert line.strip() == "Run: {initial: ':warning: x > 1', terminal: false}"
    assert line.index(":warning:") == caret.index("^")  # under the condition's first character
