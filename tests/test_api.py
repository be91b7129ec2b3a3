"""The public API (`redcube.api`): docs/api.md's example runs as shown, and the API keeps its
promises — validate never raises, load refuses invalid specs, run always returns a report."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from redcube import api
from tests.conftest import ROOT

DOC = ROOT / "docs" / "api.md"


def _block(kind: str, head: str) -> str:
    text = DOC.read_text(encoding="utf-8")
    match = re.search(rf"```{kind}{re.escape(head)}\n(.*?)```", text, re.S)
    assert match, f"docs/api.md has no ```{kind}{head} block"
    return match.group(1)


def test_the_docs_example_prints_what_the_docs_say(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    (tmp_path / "use_redcube.py").write_text(_block("python", " file=use_redcube.py"))
    done = subprocess.run(
        [sys.executable, "use_redcube.py"], cwd=tmp_path, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == _block("text", "")
    assert (tmp_path / "counter-report.json").is_file()


def test_every_public_name_is_documented() -> None:
    text = DOC.read_text(encoding="utf-8")
    for name in api.__all__:
        assert f"`{name}" in text, name


def test_validate_reports_a_missing_file_without_raising(tmp_path: Path) -> None:
    result = api.validate(tmp_path / "nowhere.yaml")
    assert not result.ok and result.system is None
    assert "nowhere.yaml" in result.errors[0].location.file


def test_load_refuses_an_invalid_spec_with_its_diagnostics() -> None:
    with pytest.raises(api.SpecError) as info:
        api.load(ROOT / "tests" / "spec" / "bad" / "hostile_fullwidth_name.yaml")
    assert "outside ASCII" in info.value.diagnostics[0].message


def test_one_system_runs_twice_the_same_way() -> None:
    system = api.load(ROOT / "specs" / "examples" / "counter.yaml")
    first = api.run(system, seed=5, duration_s=1.0).report
    second = api.run(system, seed=5, duration_s=1.0).report
    assert first["final_memory"] == second["final_memory"]
    assert first["behaviours"] == second["behaviours"]


def test_a_bad_option_is_refused_before_the_run() -> None:
    system = api.load(ROOT / "specs" / "examples" / "counter.yaml")
    with pytest.raises(api.SpecError):
        api.run(system, scenario="scenario.yaml")  # the counter has no plant to read it
