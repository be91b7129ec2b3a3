"""What the fuzzer found that needs a file system to show (symlinks, FIFOs): each once, here.

The other findings are cases of the corpora (`tests/spec/bad/`, `tests/plants/bad/`).
"""

from __future__ import annotations

import os
from pathlib import Path

from redcube.plants.base import REAL_RECEPTOR, PlantRequest, SpecDevice
from redcube.plants.scripted import ScriptedPlant
from redcube.spec.load import check_spec
from redcube.spec.types import ValueType

SPEC = """\
redcube: 1
name: h
plant: {model: scripted, scenario: loop.yaml}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
"""
DEVICES = {"S1": SpecDevice("S1", REAL_RECEPTOR, 100, {}, {"lux": ValueType("float")}, {})}


def _scripted(folder: Path, file: str) -> list:
    scenario = folder / "s.yaml"
    scenario.write_text(f"devices:\n  S1:\n    lux: {{csv: {{file: {file}}}}}\n")
    return list(ScriptedPlant.check(PlantRequest(devices=DEVICES, scenario=scenario)))


def test_a_scenario_path_into_a_symlink_loop_is_located(tmp_path: Path) -> None:
    os.symlink("loop.yaml", tmp_path / "loop.yaml")
    (tmp_path / "spec.yaml").write_text(SPEC)
    (d,) = check_spec(tmp_path / "spec.yaml").diagnostics
    assert (d.location.line, d.location.col) == (3, 36)
    assert d.message.startswith("scenario path is not usable: Symlink loop")


def test_a_csv_path_into_a_symlink_loop_is_located(tmp_path: Path) -> None:
    os.symlink("loop.csv", tmp_path / "loop.csv")
    (d,) = _scripted(tmp_path, "loop.csv")
    assert (d.location.file, d.location.line, d.location.col) == (str(tmp_path / "s.yaml"), 3, 23)
    assert d.message.startswith("CSV path is not usable: Symlink loop")


def test_a_csv_file_outside_the_scenario_s_folder_is_not_read(tmp_path: Path) -> None:
    secret = tmp_path / "secret.csv"
    secret.write_text("t,password\n0,hunter2\n")
    inner = tmp_path / "inner"
    inner.mkdir()
    os.symlink(secret, inner / "escape.csv")
    for file in ("escape.csv", "../secret.csv", str(secret)):
        (d,) = _scripted(inner, file)
        assert d.message == "the CSV file must lie in the scenario's folder or below it"
        assert "hunter2" not in d.render() and "password" not in d.render()


def test_a_fifo_is_not_opened(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "fifo.csv")
    (d,) = _scripted(tmp_path, "fifo.csv")  # reading it would wait for a writer forever
    assert d.message.startswith("CSV file not found")
