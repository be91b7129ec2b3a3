"""Every `redcube` command shown in README.md and docs/*.md runs as shown.

Commands are taken from ```sh blocks and run with the CLI in a scratch folder holding a copy
of specs/ (so files they write land there). Runs of the reference agent (alone or twice,
two_arms.yaml) get `--duration 2` appended: the full scenarios are exercised by the
end-to-end tests and the seed sweep, and would take minutes each here.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.view.rerun_log import rerun_available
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


def _trace_maker(doc: str, trace: str) -> list[str]:
    """A quick run that writes `trace`: the doc's own `redcube run … --trace trace` for 2
    simulated seconds without its video or recording, else the counter for one second."""
    for name, command in COMMANDS:
        argv = shlex.split(command)[1:]
        writes = [b for a, b in zip(argv, argv[1:], strict=False) if a == "--trace"]
        if name == doc and argv[0] == "run" and writes == [trace]:
            dropped = {"--video", "--rerun", "--duration", "--report"}
            quick = [a for i, a in enumerate(argv) if dropped.isdisjoint((a, argv[i - 1]))]
            return [*quick, "--duration", "2", "--quiet"]
    return ["run", "specs/examples/counter.yaml", "--duration", "1", "--trace", trace]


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
    long_runs = ("agent_a1", "two_arms")
    if argv[0] == "run" and any(n in argv[1] for n in long_runs) and "--duration" not in argv:
        argv += ["--duration", "2"]
    if "--rerun" in argv and not rerun_available():
        pytest.skip("the rerun extra is not installed: pip install -e '.[rerun]'")
    if argv[0] == "trace" and not Path(argv[2]).exists():
        made = CliRunner().invoke(app, _trace_maker(doc, argv[2]))
        assert made.exit_code == 0, made.output
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 0, f"{doc}: {command}\n{result.output}"
    assert "Traceback" not in result.output
    if redirect:
        Path(redirect).write_text(result.stdout)
        assert Path(redirect).stat().st_size > 0
