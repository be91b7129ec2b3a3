"""What the fuzzer found that needs a file system (symlinks, FIFOs) or Graphviz to show: each
once, here.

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


def test_thousands_of_diagnostics_read_their_file_once(tmp_path: Path, monkeypatch) -> None:
    """A mutant with 1000 copies of a bad transition gave 4000 errors; printing each read
    the 300 KB file again for its excerpt (38 s). The file is read once per command."""
    from typer.testing import CliRunner

    import redcube.errors
    from redcube.cli.main import app

    bad = "              - {target: memory, set: {n: nope}}\n" * 500
    spec = SPEC.replace("plant: {model: scripted, scenario: loop.yaml}\n", "")
    spec = spec.replace("Run: {initial: true, terminal: false}", "Run:")
    memory = "        memory: {n: {type: int}}\n"
    spec = spec.replace("        behaviours:\n", memory + "        behaviours:\n")
    spec += "            initial: true\n            terminal: false\n"
    spec += "            transitions:\n" + bad
    (tmp_path / "spec.yaml").write_text(spec)
    reads = []
    real = redcube.errors.source_lines
    monkeypatch.setattr(redcube.errors, "source_lines", lambda f: reads.append(f) or real(f))
    result = CliRunner().invoke(app, ["validate", str(tmp_path / "spec.yaml")])
    assert result.exit_code == 1
    assert result.output.count("error: unknown name 'nope'") == 500
    assert result.output.count("set: {n: nope}") == 500  # every excerpt is there
    assert reads == [str(tmp_path / "spec.yaml")]


def test_a_valid_spec_with_long_names_is_drawn_and_described(tmp_path: Path) -> None:
    """Names may be as long as one likes; 300 characters made `fsm_<name>.dot` a file name
    no file system takes, and `diagram` and `docs` of a valid spec failed (exit 1)."""
    from typer.testing import CliRunner

    from redcube.cli.main import app
    from redcube.export.diagrams import MAX_STEM

    long = "c" + "x" * 299
    spec = SPEC.replace("plant: {model: scripted, scenario: loop.yaml}\n", "").replace(
        " c:", f" {long}:"
    )
    spec += "          Other: {initial: false, terminal: true}\n".replace("Other", "O" * 200)
    (tmp_path / "spec.yaml").write_text(spec.replace("initial: true", "initial: not false"))
    runner = CliRunner()
    drawn = runner.invoke(
        app, ["diagram", str(tmp_path / "spec.yaml"), "--out", str(tmp_path / "d")]
    )
    assert drawn.exit_code == 0, drawn.output
    files = sorted(p.name for p in (tmp_path / "d").iterdir())
    assert len(files) == 2 and all(len(Path(f).stem) <= MAX_STEM for f in files), files
    described = runner.invoke(
        app, ["docs", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "x.md")]
    )
    assert described.exit_code == 0, described.output
    text = (tmp_path / "x.md").read_text()
    fsm = next(f for f in files if f.startswith("fsm_"))
    assert f"x_figures/{fsm}" in text and (tmp_path / "x_figures" / fsm).is_file()


def test_a_bad_byte_after_a_byte_order_mark_is_located(tmp_path: Path) -> None:
    """The decoder counts from after the BOM: the text before the bad byte was cut 3 bytes
    short, in the middle of a character, and decoding it raised UnicodeDecodeError."""
    path = tmp_path / "spec.yaml"
    for prefix in (b"\xef\xbb\xbf", b""):
        path.write_bytes(prefix + "redcube: 1\nname: ééé".encode() + b"\xff\n")
        (d,) = check_spec(path).diagnostics
        assert (d.location.line, d.location.col) == (2, 10), d
        assert d.message == "file is not UTF-8 text (binary?)"


def test_the_figures_of_a_spec_of_300_agents_take_few_runs_of_dot(
    tmp_path: Path, monkeypatch
) -> None:
    """A mutant with an agent copied 300 times: `docs` drew its hundreds of figures with a
    run of Graphviz each and did not answer within a minute; now DOT_BATCH figures take one
    run."""
    import copy
    import subprocess

    import pytest
    import yaml
    from typer.testing import CliRunner

    from redcube.cli.main import app
    from redcube.export import diagrams

    if diagrams.dot_program() is None:
        pytest.skip("Graphviz is not installed")
    ring = Path(__file__).resolve().parents[2] / "specs" / "examples" / "token_ring.yaml"
    tree = yaml.safe_load(ring.read_text(encoding="utf-8"))
    for i in range(300):
        tree["agents"][f"a2_{i}"] = copy.deepcopy(tree["agents"]["a2"])
    spec = tmp_path / "ring.yaml"
    spec.write_text(yaml.safe_dump(tree, sort_keys=False))
    runs = []
    real = subprocess.run
    monkeypatch.setattr(subprocess, "run", lambda argv, **kw: runs.append(argv) or real(argv, **kw))
    result = CliRunner().invoke(app, ["docs", str(spec), "-o", str(tmp_path / "ring.md")])
    assert result.exit_code == 1 and "Traceback" not in result.output  # a2_0... is no peer
    figures = list((tmp_path / "ring_figures").glob("*.svg"))
    assert len(figures) > 300
    assert len(runs) <= -(-len(figures) // diagrams.DOT_BATCH)
