"""`redcube diagram`, end to end: every command form shown in docs/diagrams.md, and errors."""

from __future__ import annotations

import shlex
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.export import diagrams as diagrams_module
from redcube.spec.load import check_spec

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "diagrams.md"
TRAFFIC_LIGHT = ROOT / "specs" / "examples" / "traffic_light.yaml"


def guide_commands(command: str) -> list[list[str]]:
    """The `$ redcube COMMAND …` lines of the guide's console blocks, as argument lists."""
    lines = [line[2:] for line in GUIDE.read_text(encoding="utf-8").splitlines()
             if line.startswith(f"$ redcube {command}")]
    return [shlex.split(line)[1:] for line in lines]


def absolute_specs(args: list[str]) -> list[str]:
    return [str(ROOT / a) if a.startswith("specs/") else a for a in args]


@pytest.mark.parametrize("args", guide_commands("diagram"), ids=" ".join)
def test_every_form_in_the_guide(runner: CliRunner, tmp_path: Path, monkeypatch, args) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, absolute_specs(args))
    spec = ROOT / args[1]
    assert result.exit_code == (0 if check_spec(spec).ok else 1), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    written = [Path(line) for line in result.stdout.splitlines() if line.strip()]
    assert written and all(p.is_file() and p.stat().st_size > 0 for p in written)
    fmt = args[args.index("--format") + 1] if "--format" in args else "dot"
    suffix = {"dot": ".dot", "mermaid": ".mmd", "svg": ".svg", "png": ".png"}[fmt]
    if diagrams_module.dot_program() is not None or fmt in ("dot", "mermaid"):
        assert {p.suffix for p in written} == {suffix}
    view = args[args.index("--view") + 1] if "--view" in args else "all"
    names = {p.stem for p in written}
    assert ("structure" in names) == (view in ("structure", "all"))
    assert any(n.startswith("fsm_") for n in names) == (view in ("fsm", "all"))


def test_default_folder_and_names(runner: CliRunner, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT)])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in (tmp_path / "diagrams").iterdir())
    assert names == sorted(["structure.dot", "fsm_controller.dot", "fsm_button.dot",
                            "fsm_lamps.dot", "dfd_controller_Rest.dot", "dfd_controller_Start.dot",
                            "dfd_controller_Cycle.dot", "dfd_button_Sense.dot",
                            "dfd_lamps_Hold.dot", "dfd_lamps_Switch.dot"])


def test_missing_spec_is_a_located_message(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(app, ["diagram", str(tmp_path / "nope.yaml"), "--out", str(tmp_path)])
    assert result.exit_code == 1
    assert "spec file not found" in result.output and "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_unreadable_yaml_writes_nothing(runner: CliRunner, tmp_path: Path) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text("redcube: 1\nname: [unclosed\n")
    result = runner.invoke(app, ["diagram", str(spec), "--out", str(tmp_path / "out")])
    assert result.exit_code == 1
    assert f"{spec}:" in result.output
    assert not (tmp_path / "out").exists()


def test_invalid_spec_still_draws_its_valid_parts(runner: CliRunner, tmp_path: Path) -> None:
    spec = tmp_path / "broken.yaml"
    shutil.copytree(TRAFFIC_LIGHT.parent / "scenarios", tmp_path / "scenarios")
    spec.write_text(TRAFFIC_LIGHT.read_text().replace("traffic_light:advance_phase",
                                                      "traffic_light:advance"))
    out = tmp_path / "out"
    result = runner.invoke(app, ["diagram", str(spec), "--out", str(out)])
    assert result.exit_code == 1
    assert "does not resolve" in result.output and "invalid (1 error)" in result.output
    assert (out / "structure.dot").is_file() and (out / "dfd_controller_Start.dot").is_file()
    assert not (out / "dfd_controller_Cycle.dot").exists()
    assert '"fsm:b.Cycle"' not in (out / "fsm_controller.dot").read_text()


def test_unwritable_output_is_a_clear_message(runner: CliRunner, tmp_path: Path) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    result = runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--out", str(blocker / "sub")])
    assert result.exit_code == 1
    assert "error: cannot create the output folder" in result.output
    assert "Traceback" not in result.output
    result = runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--out", str(blocker)])
    assert result.exit_code == 1 and "is not a folder" in result.output


def test_svg_without_graphviz_writes_dot_and_says_so(runner: CliRunner, tmp_path: Path,
                                                     monkeypatch) -> None:
    monkeypatch.setattr(diagrams_module, "dot_program", lambda: None)
    result = runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--format", "svg",
                                 "--view", "fsm", "--out", str(tmp_path)])
    assert result.exit_code == 0
    assert "warning: Graphviz's `dot` program is not installed" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "fsm_button.dot", "fsm_controller.dot", "fsm_lamps.dot"]


@pytest.mark.skipif(diagrams_module.dot_program() is None, reason="Graphviz is not installed")
@pytest.mark.parametrize(("fmt", "magic"), [("svg", b"<?xml"), ("png", b"\x89PNG")])
def test_rendered_formats(runner: CliRunner, tmp_path: Path, fmt: str, magic: bytes) -> None:
    result = runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--view", "structure",
                                 "--format", fmt, "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / f"structure.{fmt}").read_bytes().startswith(magic)


def test_usage_errors_are_exit_2(runner: CliRunner) -> None:
    assert runner.invoke(app, ["diagram"]).exit_code == 2
    assert runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--view", "nope"]).exit_code == 2
    assert runner.invoke(app, ["diagram", str(TRAFFIC_LIGHT), "--format", "gif"]).exit_code == 2


@pytest.mark.skipif(diagrams_module.dot_program() is None, reason="Graphviz is not installed")
def test_many_diagrams_are_rendered_a_batch_a_run_and_a_refused_one_is_named(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import subprocess

    from redcube.export.diagrams import DOT_BATCH, ExportError, render_all_with_dot

    files = []
    for i in range(DOT_BATCH + 3):
        files.append(tmp_path / f"g{i}.x.dot")
        files[-1].write_text(f"digraph {{ a{i} -> b }}\n")
    runs: list[list[str]] = []
    real = subprocess.run
    monkeypatch.setattr(subprocess, "run", lambda argv, **kw: runs.append(argv) or real(argv, **kw))
    program = diagrams_module.dot_program()
    written = render_all_with_dot(files, "svg", program)
    assert len(runs) == 2  # DOT_BATCH files, then 3
    assert written == [f.with_suffix(".svg") for f in files]
    assert all(p.read_bytes().startswith(b"<?xml") for p in written)
    assert sorted(p.name for p in tmp_path.iterdir() if ".dot." in p.name) == []
    files[5].write_text("digraph { a -> }\n")
    runs.clear()
    with pytest.raises(ExportError, match=f"Graphviz refused {files[5]}"):
        render_all_with_dot(files, "svg", program)
    assert len(runs) == 1 + 6  # the batch, then its files one by one up to the refused one
