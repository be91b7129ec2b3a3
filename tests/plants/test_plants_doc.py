"""docs/plants.md runs as written.

The same mechanism as tests/spec/test_docs_examples.py: fenced blocks are read in order,
```python file=NAME and ```yaml file=NAME write NAME into a scratch folder, and each
`$ redcube …` line of a ```console block runs there and must print exactly the lines that
follow it. One addition: ```yaml file=NAME base=OTHER writes OTHER (written before) with
the block's keys merged into it, as the doc says in words. The folder the doc calls
/home/me/tank is the scratch folder. (The ```sh commands run in tests/test_docs_commands.py.)
"""

from __future__ import annotations

import json
import re
import shlex
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.plants import Plant, PlantRequest, plant_for
from redcube.spec.bindings import BLOCKS_GROUP, PLANTS_GROUP
from redcube.spec.source import parse_yaml
from tests.conftest import ROOT

DOC = ROOT / "docs" / "plants.md"
FENCE = re.compile(r"^```(\S*)([^\n]*)\n(.*?)^```\s*$", re.S | re.M)
DOC_FOLDER = "/home/me/tank"


@dataclass(frozen=True)
class Block:
    lang: str
    file: str | None
    base: str | None
    body: str


def blocks() -> list[Block]:
    """The doc's fenced blocks, in order, with their `file=` and `base=` names."""
    out = []
    for lang, info, body in FENCE.findall(DOC.read_text(encoding="utf-8")):
        file, base = (re.search(rf"{key}=(\S+)", info) for key in ("file", "base"))
        out.append(Block(lang, file and file.group(1), base and base.group(1), body))
    return out


def merged(base: Any, extra: Any) -> Any:
    """`base` with the mappings of `extra` merged in, key by key; a key set to null in
    `extra` is removed."""
    if not (isinstance(base, dict) and isinstance(extra, dict)):
        return extra
    out = {**base, **{k: merged(base.get(k), v) for k, v in extra.items()}}
    return {k: v for k, v in out.items() if not (k in extra and extra[k] is None)}


def write(block: Block, folder: Path) -> None:
    body = block.body
    if block.base is not None:
        base = yaml.safe_load((folder / block.base).read_text(encoding="utf-8"))
        body = yaml.safe_dump(merged(base, yaml.safe_load(body)), sort_keys=False)
    (folder / block.file).write_text(body, encoding="utf-8")


def console(body: str) -> list[tuple[str, list[str]]]:
    """(command, expected output lines) for each `$ ` line of a console block."""
    runs: list[tuple[str, list[str]]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            runs.append((line[2:], []))
        else:
            runs[-1][1].append(line)
    return runs


def run(command: str, folder: Path) -> tuple[int, list[str]]:
    argv = shlex.split(command)
    assert argv[0] == "redcube"
    result = CliRunner().invoke(app, argv[1:])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    text = result.output
    for path in {str(folder), str(folder.resolve())}:
        text = text.replace(path, DOC_FOLDER)
    return result.exit_code, [line.rstrip() for line in text.splitlines()]


@pytest.fixture
def doc_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A scratch folder holding every file the doc writes; the current folder."""
    monkeypatch.chdir(tmp_path)
    for block in blocks():
        if block.file:
            write(block, tmp_path)
    return tmp_path


def test_the_console_examples_print_what_the_doc_shows(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    ran = 0
    for block in blocks():
        if block.file:
            write(block, tmp_path)
        if block.lang != "console":
            continue
        for command, expected in console(block.body):
            code, shown = run(command, tmp_path)
            assert "Traceback" not in "\n".join(shown)
            assert shown == expected, command
            failed = any("error:" in line for line in expected)
            assert code == (1 if failed else 0), command
            ran += 1
    assert ran >= 5


def test_the_report_holds_the_summary_the_doc_shows(doc_folder: Path) -> None:
    assert run("redcube run tank.yaml --report tank.json --quiet", doc_folder)[0] == 0
    report = json.loads((doc_folder / "tank.json").read_text(encoding="utf-8"))
    shown = [json.loads(b.body) for b in blocks() if b.lang == "json"][0]
    assert report["plant"] == shown
    assert report["outcome"] == "duration" and report["sim_time_s"] == 600.0


def test_the_replay_on_the_scripted_plant_records_what_the_doc_shows(doc_folder: Path) -> None:
    code, _ = run("redcube run tank_replay.yaml --report replay.json --quiet", doc_folder)
    assert code == 0
    report = json.loads((doc_folder / "replay.json").read_text(encoding="utf-8"))
    shown = [json.loads(b.body) for b in blocks() if b.lang == "json"][1]
    assert report["plant"] == shown and report["sim_time_s"] == 60.0


def test_a_plant_that_raises_still_gets_its_report(doc_folder: Path) -> None:
    code, _ = run("redcube run faulty_tank.yaml --report faulty.json --quiet", doc_folder)
    assert code == 1
    report = json.loads((doc_folder / "faulty.json").read_text(encoding="utf-8"))
    assert report["outcome"] == "error" and report["sim_time_s"] == 5.0
    assert report["message"].startswith("t = 5.000 s: plant FaultyTank raised TimeoutError")
    assert report["plant"]["model"] == "faulty_tank:FaultyTank"
    assert report["plant"]["valve_openings"] == 1


def tank(folder: Path, **params: Any) -> Any:
    return plant_for("tank:Tank", folder)(PlantRequest(params=params))


def test_the_progress_text_is_the_docs(doc_folder: Path) -> None:
    plant = tank(doc_folder, initial_m=0.43)
    plant.actuate("V1", {"open": True})
    assert plant.progress_text() == "level 0.43 m, valve open"
    text = " ".join(DOC.read_text(encoding="utf-8").split())
    assert "`t = 42.5 / 90 s level 0.43 m, valve open`" in text  # the bar
    assert "simulated (47 %), 20 s elapsed, about 22 s left; level 0.43 m, valve open`" in text


def test_the_tank_refuses_bad_params_at_their_key(doc_folder: Path) -> None:
    cls = plant_for("tank:Tank", doc_folder)
    bad = {"area": 0.5, "inflow_l_s": float("nan"), "area_m2": 0, "noise_m": "low"}
    problems = list(cls.check(PlantRequest(params=bad)))
    assert [p.path[-1] for p in problems] == list(bad)
    assert problems[0].hint == "did you mean 'area_m2'?" and problems[0].key
    assert [p.message for p in problems[1:]] == [
        "inflow_l_s must be finite and positive, not nan",
        "area_m2 must be finite and positive, not 0",
        "noise_m must be a number, not str",
    ]


def test_every_part_of_the_contract_is_documented() -> None:
    text = DOC.read_text(encoding="utf-8")
    names = [n for n in vars(Plant) if not n.startswith("_") or n == "__init__"]
    assert len(names) >= 17
    assert [n for n in names if f"`{n}" not in text] == []


def test_every_block_parses_and_fits_the_line_length() -> None:
    for block in blocks():
        if block.lang == "yaml":
            parse_yaml(block.body, DOC.name)
        elif block.lang == "json":
            json.loads(block.body)
        elif block.lang == "toml":
            tomllib.loads(block.body)
        elif block.lang == "python":
            compile(block.body, block.file or "<doc>", "exec")
            assert max(len(line) for line in block.body.splitlines()) <= 100


def test_the_entry_point_groups_are_the_code_s() -> None:
    tables = [tomllib.loads(b.body) for b in blocks() if b.lang == "toml"]
    groups = {group for t in tables for group in t["project"]["entry-points"]}
    assert groups == {PLANTS_GROUP, BLOCKS_GROUP}


def _slug(heading: str) -> str:
    return re.sub(r"[^a-z0-9 -]", "", heading.lower()).replace(" ", "-")


def test_the_links_within_the_doc_reach_a_heading() -> None:
    text = DOC.read_text(encoding="utf-8")
    headings = {_slug(h) for h in re.findall(r"^#+ (.+)$", text, re.M)}
    links = re.findall(r"\]\(#([^)]+)\)", text)
    assert links and [link for link in links if link not in headings] == []
    for page in re.findall(r"\]\(([a-z-]+\.md)\)", text):
        assert (DOC.parent / page).is_file(), page


def test_the_readme_lists_the_doc() -> None:
    assert "docs/plants.md" in (ROOT / "README.md").read_text(encoding="utf-8")
