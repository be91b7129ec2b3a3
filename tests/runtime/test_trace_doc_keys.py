"""docs/semantics.md's table of trace records says what a trace holds: every key a record
has is documented for its type, every documented key occurs, and a key documented as a
mapping (`key` (A → B …)) is one, a key documented as a text is one."""

from __future__ import annotations

import json
import re
from pathlib import Path

from typer.testing import CliRunner

from redcube.cli.main import app

ROOT = Path(__file__).resolve().parents[2]
SEMANTICS = ROOT / "docs" / "semantics.md"
THERMOSTAT = ROOT / "specs" / "examples" / "thermostat.yaml"


def documented() -> dict[str, dict[str, str]]:
    """Record type → {top-level key: what the table says of it in its parentheses}."""
    out: dict[str, dict[str, str]] = {}
    for line in SEMANTICS.read_text(encoding="utf-8").splitlines():
        row = re.match(r"^\| `(\w+)` \| (.+) \|$", line)
        if row is None or row[1] == "type":  # the table's own header
            continue
        keys: dict[str, str] = {}
        depth, last, i, text = 0, None, 0, row[2]
        while i < len(text):
            ch = text[i]
            if ch == "(":
                depth += 1
                start = i
                while depth:  # the parenthesis that closes this one
                    i += 1
                    depth += {"(": 1, ")": -1}.get(text[i], 0)
                if last is not None:
                    keys[last] = text[start + 1:i]
                last = None
            elif ch == "`":
                end = text.index("`", i + 1)
                last = text[i + 1:end]
                keys[last] = ""
                i = end
            i += 1
        out[row[1]] = keys
    return out


def test_the_trace_has_the_keys_the_semantics_documents(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    result = CliRunner().invoke(app, ["run", str(THERMOSTAT), "--duration", "10", "--trace",
                                      str(trace), "--quiet"])
    assert result.exit_code == 0, result.output
    records = [json.loads(line) for line in trace.read_text(encoding="utf-8").splitlines()]
    table = documented()
    assert set(table) == {"header", "step", "actuate", "end"}
    seen: dict[str, set[str]] = {t: set() for t in table}
    for record in records:
        kind = record.pop("type")
        assert set(record) <= set(table[kind]), (kind, set(record) - set(table[kind]))
        seen[kind] |= set(record)
        for key, value in record.items():
            said = table[kind][key]
            if "→" in said.split(",")[0]:
                assert isinstance(value, dict), (kind, key, value)
            if said.startswith("a text"):
                assert isinstance(value, str), (kind, key, value)
    for kind, keys in table.items():
        assert seen[kind] == set(keys), (kind, set(keys) - seen[kind])
