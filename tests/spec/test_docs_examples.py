"""docs/spec-reference.md and docs/predicates.md run as written.

Fenced blocks are read in order: ```yaml file=NAME and ```python file=NAME write NAME into a
scratch folder; each `$ redcube …` line of a ```console block runs there and must print
exactly the lines that follow it; each `redcube …` line of a ```sh block runs in a copy of
specs/ and must succeed. Every YAML and JSON block must parse, every key of the format must
be documented, and the tables of forms and limits must match the code.
"""

from __future__ import annotations

import json
import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest
from spec_corpus import HERE
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.expr import proofs
from redcube.expr.bound import Scope, bind
from redcube.expr.parse import MAX_LENGTH, parse_predicate
from redcube.expr.render import to_latex, to_unicode
from redcube.spec import model, source
from redcube.spec.source import parse_yaml
from redcube.spec.types import ValueType

ROOT = HERE.parent.parent
REFERENCE = ROOT / "docs" / "spec-reference.md"
PREDICATES = ROOT / "docs" / "predicates.md"
DOCS = [REFERENCE, PREDICATES]
FENCE = re.compile(r"^```(\S*)([^\n]*)\n(.*?)^```\s*$", re.S | re.M)


@dataclass(frozen=True)
class Block:
    lang: str
    file: str | None
    body: str


def blocks(doc: Path) -> list[Block]:
    out = []
    for lang, info, body in FENCE.findall(doc.read_text(encoding="utf-8")):
        match = re.search(r"file=(\S+)", info)
        out.append(Block(lang, match.group(1) if match else None, body))
    return out


def _run(argv: list[str]) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, argv)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.output, result.stdout


def _console(body: str) -> list[tuple[str, list[str]]]:
    """(command, expected output lines) for each `$ ` line of a console block."""
    runs: list[tuple[str, list[str]]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            runs.append((line[2:], []))
        else:
            runs[-1][1].append(line)
    return runs


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: d.name)
def test_console_examples_print_what_the_doc_shows(
    doc: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    ran = 0
    for block in blocks(doc):
        if block.file:
            (tmp_path / block.file).write_text(block.body, encoding="utf-8")
        if block.lang != "console":
            continue
        for command, expected in _console(block.body):
            redirect = None
            if ">" in command:
                command, redirect = (part.strip() for part in command.split(">", 1))
            argv = shlex.split(command)
            assert argv[0] == "redcube"
            code, output, stdout = _run(argv[1:])
            assert "Traceback" not in output
            if redirect:
                Path(redirect).write_text(stdout, encoding="utf-8")
                assert code == 0
            else:
                shown = [line.rstrip() for line in output.splitlines()]
                assert shown == expected, f"{doc.name}: {command}"
                invalid = any(": invalid (" in line for line in expected)
                assert code == (1 if invalid else 0)
            ran += 1
    assert ran >= 2


def _sh_commands() -> list[tuple[str, str]]:
    return [
        (doc.name, line.strip())
        for doc in DOCS
        for block in blocks(doc)
        if block.lang == "sh"
        for line in block.body.splitlines()
        if line.strip().startswith("redcube ")
    ]


SH = _sh_commands()


@pytest.mark.parametrize(("doc", "command"), SH, ids=[f"{d}: {c}" for d, c in SH])
def test_sh_commands_run(
    doc: str, command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    monkeypatch.chdir(tmp_path)
    code, output, _ = _run(shlex.split(command)[1:])
    assert code == 0, f"{doc}: {command}\n{output}"
    assert "Traceback" not in output


def test_the_schema_written_by_the_doc_checks_the_example(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    monkeypatch.chdir(tmp_path)
    code, _, stdout = _run(["schema"])
    assert code == 0
    schema = json.loads(stdout)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    validator = jsonschema.Draft202012Validator(schema)
    example = next(b for b in blocks(REFERENCE) if b.file == "cooling_fan.yaml")
    assert example.body.startswith("# yaml-language-server: $schema=redcube.schema.json\n")
    for text in (example.body, (ROOT / "specs" / "agent_a1.yaml").read_text(encoding="utf-8")):
        assert list(validator.iter_errors(parse_yaml(text).data)) == []
    broken = parse_yaml(
        example.body.replace("        period_reason:", "        perod: 1\n        period_reason:")
    )
    assert list(validator.iter_errors(broken.data))


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: d.name)
def test_every_yaml_and_json_block_parses(doc: Path) -> None:
    for block in blocks(doc):
        if block.lang == "yaml":
            parse_yaml(block.body, doc.name)
        elif block.lang == "json":
            json.loads(block.body)


def test_every_key_of_the_format_is_documented() -> None:
    text = REFERENCE.read_text(encoding="utf-8")
    models = [
        v for v in vars(model).values() if isinstance(v, type) and issubclass(v, model._Strict)
    ]
    keys = {
        f.alias or name
        for m in models
        if m is not model._Strict
        for name, f in m.model_fields.items()
    }
    assert len(keys) > 40
    missing = sorted(k for k in keys if f"`{k}`" not in text)
    assert missing == []


def _spaced(n: int) -> str:
    return f"{n:,}".replace(",", " ")


def test_the_documented_limits_are_the_code_s() -> None:
    text = REFERENCE.read_text(encoding="utf-8")
    assert f"2 MiB ({_spaced(source.MAX_FILE_BYTES)} bytes)" in text
    assert f"| {_spaced(source.MAX_NODES)} |" in text
    assert f"| nesting depth | {source.MAX_DEPTH} |" in text
    assert f"{_spaced(MAX_LENGTH)} characters" in text
    assert f"| proof time | {proofs.DEFAULT_TIMEOUT_S:g} s per subsystem" in text
    predicates = PREDICATES.read_text(encoding="utf-8")
    flat = " ".join(predicates.split())
    assert f"the solver has {proofs.DEFAULT_TIMEOUT_S:g} seconds for all the questions" in flat
    assert f"each remaining question still gets {proofs.GRACE_MS / 1000:g} s" in flat
    assert f"at most {_spaced(MAX_LENGTH)} characters" in predicates


A1_SCOPE = Scope(
    memory={
        "STATUS": ValueType("enum", values=("FREE", "BUSY")),
        "w_p": ValueType("float", unit="m"),
    },
    inputs={"x_r": {"w": ValueType("float", unit="m")}, "x_c": {"n_d": ValueType("int")}},
)


def _forms() -> list[tuple[str, str, str]]:
    text = PREDICATES.read_text(encoding="utf-8")
    table = text.split("| condition | Unicode | LaTeX |", 1)[1].split("\n\n", 1)[0]
    rows = []
    for line in table.strip().splitlines()[1:]:
        cells = [c.strip().strip("`") for c in line.strip().strip("|").split(" | ")]
        rows.append((cells[0], cells[1], cells[2]))
    return rows


FORMS = _forms()


@pytest.mark.parametrize(("condition", "unicode", "latex"), FORMS, ids=[f[0] for f in FORMS])
def test_the_table_of_forms(condition: str, unicode: str, latex: str) -> None:
    node = bind(parse_predicate(condition), A1_SCOPE)
    assert to_unicode(node) == unicode
    assert to_latex(node) == latex


def test_the_documented_representatives() -> None:
    assert proofs.representatives([0.5, 2.0], False) == (-0.5, 0.5, 1.0, 1.25, 1.5, 2.0, 3.0)
    assert proofs.representatives([0.5, 2.0], True) == (0.0, 1.0, 2.0, 3.0)
    text = " ".join(PREDICATES.read_text(encoding="utf-8").split())
    assert "−0.5, 0.5, 1, 1.25, 1.5, 2 and 3" in text and "0, 1, 2 and 3" in text
