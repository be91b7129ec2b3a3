"""`redcube docs`, end to end: every command form shown in docs/diagrams.md, and errors."""

from __future__ import annotations

import os
import shlex
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.export import diagrams as diagrams_module
from redcube.export.docs import render
from redcube.spec.load import check_spec

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "diagrams.md"
TRAFFIC_LIGHT = ROOT / "specs" / "examples" / "traffic_light.yaml"


def guide_commands(command: str) -> list[list[str]]:
    """The `$ redcube COMMAND …` lines of the guide's console blocks, as argument lists."""
    lines = [line[2:] for line in GUIDE.read_text(encoding="utf-8").splitlines()
             if line.startswith(f"$ redcube {command}")]
    return [shlex.split(line)[1:] for line in lines]


@pytest.mark.parametrize("args", guide_commands("docs"), ids=" ".join)
def test_every_form_in_the_guide(runner: CliRunner, tmp_path: Path, monkeypatch, args) -> None:
    """Run from a scratch folder that links to the specs, so paths stay as shown."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "specs").symlink_to(ROOT / "specs", target_is_directory=True)
    result = runner.invoke(app, args)
    spec = ROOT / args[1]
    assert result.exit_code == (0 if check_spec(spec).ok else 1), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    if "-o" not in args:
        assert result.stdout.startswith("# traffic\\_light: formal description\n")
        assert list(tmp_path.iterdir()) == [tmp_path / "specs"]
        return
    out = tmp_path / args[args.index("-o") + 1]
    text = out.read_text(encoding="utf-8")
    figures = out.with_name(f"{out.stem}_figures")
    assert sorted(p.suffix for p in figures.iterdir()).count(".dot") >= 4
    if "--format" in args and args[args.index("--format") + 1] == "latex":
        assert text.startswith("\\documentclass") and text.rstrip().endswith("\\end{document}")
    else:
        assert f"from `../specs/{spec.name}`" in text
        assert f"[structure.dot]({figures.name}/structure.dot)" in text


def test_written_text_is_the_rendered_description(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "doc" / "tl.md"
    result = runner.invoke(app, ["docs", str(TRAFFIC_LIGHT), "-o", str(out)])
    assert result.exit_code == 0, result.output
    checked = check_spec(TRAFFIC_LIGHT)
    source = Path(os.path.relpath(TRAFFIC_LIGHT, out.parent)).as_posix()
    expected = render(checked.system, [], "md", source=source, figures_dir="tl_figures")
    assert out.read_text(encoding="utf-8") == expected
    assert str(out) in result.stdout and "figure files" in result.stdout


def test_figures_without_graphviz(runner: CliRunner, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(diagrams_module, "dot_program", lambda: None)
    out = tmp_path / "tl.md"
    result = runner.invoke(app, ["docs", str(TRAFFIC_LIGHT), "-o", str(out)])
    assert result.exit_code == 0
    assert "warning: Graphviz's `dot` program is not installed" in result.output
    suffixes = {p.suffix for p in (tmp_path / "tl_figures").iterdir()}
    assert suffixes == {".dot", ".mmd"}


def test_missing_spec(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(app, ["docs", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "x.md")])
    assert result.exit_code == 1
    assert "spec file not found" in result.output and "Traceback" not in result.output
    assert not (tmp_path / "x.md").exists()


def test_invalid_spec_is_described_with_its_errors(runner: CliRunner, tmp_path: Path) -> None:
    spec = tmp_path / "broken.yaml"
    spec.write_text(TRAFFIC_LIGHT.read_text().replace("traffic_light:rising_edge",
                                                      "traffic_light:rising"))
    result = runner.invoke(app, ["docs", str(spec), "-o", str(tmp_path / "broken.md")])
    assert result.exit_code == 1
    assert "does not resolve" in result.output
    text = (tmp_path / "broken.md").read_text(encoding="utf-8")
    assert "## Problems" in text and "#### Behaviour `Cycle`" in text


def test_unwritable_output(runner: CliRunner, tmp_path: Path) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    result = runner.invoke(app, ["docs", str(TRAFFIC_LIGHT), "-o", str(blocker / "doc.md")])
    assert result.exit_code == 1
    assert result.output.startswith("error: ") and "Traceback" not in result.output


def test_usage_errors_are_exit_2(runner: CliRunner) -> None:
    assert runner.invoke(app, ["docs"]).exit_code == 2
    assert runner.invoke(app, ["docs", str(TRAFFIC_LIGHT), "--format", "html"]).exit_code == 2
