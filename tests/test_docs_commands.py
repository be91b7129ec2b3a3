"""Every `redcube` command shown in README.md and docs/*.md runs as shown.

Commands are taken from ```sh blocks and run with the CLI in a scratch folder holding a copy
of specs/ (so files they write land there). Runs of the reference agent get
`--duration 2` appended: the full scenarios are exercised by the end-to-end tests and the
seed sweep, and would take minutes each here.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from tests.conftest import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"```sh\n(.*?)```", re.S)


def documented_commands() -> list[tuple[str, str]]:
    out = []
    for doc in DOCS:
        if doc.name == "campaigns.md":  # tests/campaign/test_campaigns_doc.py runs them (with Ray)
            continue
        for block in BLOCK.findall(doc.read_text(encoding="utf-8")):
            for line in block.splitlines():
                line = line.strip()
                if line.startswith("redcube "):
                    out.append((doc.name, line))
    return out


COMMANDS = documented_commands()


def test_the_docs_show_commands():
    assert len(COMMANDS) >= 8


@pytest.mark.parametrize(("doc", "command"), COMMANDS, ids=[f"{d}: {c}" for d, c in COMMANDS])
def test_documented_command_runs(doc, command, tmp_path, monkeypatch):
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    monkeypatch.chdir(tmp_path)
    redirect = None
    if ">" in command:
        command, redirect = (part.strip() for part in command.split(">", 1))
    argv = shlex.split(command)[1:]
    if argv[0] == "run" and "agent_a1" in argv[1] and "--duration" not in argv:
        argv += ["--duration", "2"]
    if argv[:2] == ["trace", "summary"] and not Path(argv[2]).exists():
        CliRunner().invoke(
            app, ["run", "specs/examples/counter.yaml", "--duration", "1", "--trace", argv[2]]
        )
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 0, f"{doc}: {command}\n{result.output}"
    assert "Traceback" not in result.output
    if redirect:
        Path(redirect).write_text(result.stdout)
        assert Path(redirect).stat().st_size > 0
