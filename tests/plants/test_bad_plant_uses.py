"""The corpus of bad plant uses: each gives its one located message, through the CLI, exit 1.

Each spec under `bad/` starts with a line

    # expect: [FILE:]LINE:COL: error: MESSAGE [| hint: HINT]

naming the one error `redcube validate` must print: in the spec itself, or in the file
FILE beside it (a scenario, a CSV). `{here}` stands for the corpus folder. A spec whose
line says `# expect at run:` is wrong in a way only the plant's code can tell (validate
runs none): validate passes it, and `redcube run` refuses it, before anything runs, with
that error.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.spec.load import check_spec

HERE = Path(__file__).resolve().parent / "bad"
_ALL = sorted(p for p in HERE.glob("*.yaml") if ".scenario" not in p.name)
AT_RUN = [p for p in _ALL if p.read_text(encoding="utf-8").startswith("# expect at run:")]
SPECS = [p for p in _ALL if p not in AT_RUN]
_EXPECT = re.compile(
    r"^# expect(?: at run)?: (?:(?P<file>[\w.]+):)?(?P<line>\d+):(?P<col>\d+): error: "
    r"(?P<message>.+?)(?: \| hint: (?P<hint>.+))?$"
)


def _expected(spec: Path) -> re.Match[str]:
    match = _EXPECT.match(spec.read_text(encoding="utf-8").splitlines()[0])
    assert match, f"{spec.name} has no '# expect:' line"
    return match


def test_the_corpus_is_large_enough() -> None:
    assert len(SPECS) >= 15 and AT_RUN


@pytest.mark.parametrize("spec", AT_RUN, ids=lambda p: p.stem)
def test_a_fault_only_the_plant_s_code_shows_is_refused_when_the_run_starts(
    spec: Path, tmp_path: Path
) -> None:
    e = _expected(spec)
    checked = CliRunner().invoke(app, ["validate", str(spec)])
    assert checked.exit_code == 0, checked.output
    assert "when the spec runs (validate runs no code of yours)" in checked.output
    report = tmp_path / "report.json"
    result = CliRunner().invoke(app, ["run", str(spec), "--report", str(report)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert f"{spec}:{e['line']}:{e['col']}: error: {e['message']}" in result.output
    assert "nothing was run" in result.output and not report.exists()


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_bad_plant_use_is_one_located_error(spec: Path) -> None:
    e = _expected(spec)
    where = str(HERE / e["file"]) if e["file"] else str(spec)
    message = e["message"].replace("{here}", str(HERE))
    errors = check_spec(spec).errors
    shown = "\n".join(d.render(with_excerpt=False) for d in errors)
    assert len(errors) == 1, shown
    d = errors[0]
    assert (d.location.file, d.location.line, d.location.col) == (
        where,
        int(e["line"]),
        int(e["col"]),
    ), shown
    assert d.message == message, shown
    if e["hint"]:
        assert d.hint is not None and e["hint"].replace("{here}", str(HERE)) in d.hint, shown


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_bad_plant_use_through_the_cli(spec: Path) -> None:
    e = _expected(spec)
    where = str(HERE / e["file"]) if e["file"] else str(spec)
    for command in (["validate", str(spec)], ["run", str(spec), "--duration", "0.1"]):
        result = CliRunner().invoke(app, command)
        assert result.exit_code == 1, result.output
        assert "Traceback" not in result.output
        assert f"{where}:{e['line']}:{e['col']}: error: " in result.output


LAMP = (HERE / "wrong_kind.yaml").read_text(encoding="utf-8").split("\n", 1)[1]
"""A valid spec of a lamp L1 and a light sensor S1 (once its S1 is made a receptor again)."""


def _lamp_spec(tmp_path: Path, model: str, scenario: str | None = None) -> Path:
    text = LAMP.replace("kind: real_effector\n    inputs: {}", "kind: real_receptor")
    plant = f"plant: {{model: {model}" + (f", scenario: {scenario}" if scenario else "") + "}"
    text = re.sub(r"^plant: .*$", plant, text, flags=re.M)
    (tmp_path / "plants_for_tests.py").write_text((HERE / "plants_for_tests.py").read_text())
    spec = tmp_path / "lamp.yaml"
    spec.write_text(text, encoding="utf-8")
    assert check_spec(spec).ok, check_spec(spec).diagnostics
    return spec


def test_a_plant_raising_in_its_constructor_ends_with_the_report(tmp_path: Path) -> None:
    import json

    spec = _lamp_spec(tmp_path, "plants_for_tests:BrokenStart")
    report, trace = tmp_path / "report.json", tmp_path / "trace.jsonl"
    result = CliRunner().invoke(
        app, ["run", str(spec), "--report", str(report), "--trace", str(trace)]
    )
    assert result.exit_code == 1 and "Traceback" not in result.output
    source = (tmp_path / "plants_for_tests.py").read_text().splitlines()
    line = next(n for n, row in enumerate(source, 1) if "not connected" in row)
    assert (
        "plant BrokenStart failed to start: RuntimeError: the lamp's driver is not connected"
        in result.output
    )
    assert f"at {tmp_path / 'plants_for_tests.py'}:{line}: raise RuntimeError" in result.output
    data = json.loads(report.read_text())
    assert data["outcome"] == "error" and "failed to start" in data["message"]
    records = [json.loads(r) for r in trace.read_text().splitlines()]
    assert records[0]["type"] == "header" and records[-1]["type"] == "end"
    assert records[-1]["reason"] == "error"


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--video", "v.mp4"], "--video: error: plant 'scripted' cannot film a run"),
        (["--gui"], "--gui: error: plant 'scripted' has no window to show"),
        (["--scenario", "nowhere.yaml"], "nowhere.yaml: error: scenario file not found"),
    ],
)
def test_options_the_plant_cannot_honour_are_refused(
    tmp_path: Path, options: list[str], message: str
) -> None:
    spec = _lamp_spec(tmp_path, "scripted")
    report = tmp_path / "report.json"
    args = [o if not o.endswith((".mp4", ".yaml")) else str(tmp_path / o) for o in options]
    result = CliRunner().invoke(app, ["run", str(spec), "--report", str(report), *args])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert message.replace("nowhere.yaml", str(tmp_path / "nowhere.yaml")) in result.output
    assert "nothing was run" in result.output and not report.exists()


def test_scenario_option_on_a_plant_without_scenarios(tmp_path: Path) -> None:
    spec = _lamp_spec(tmp_path, "plants_for_tests:Slow")
    (tmp_path / "s.yaml").write_text("seed: 1\n")
    result = CliRunner().invoke(app, ["run", str(spec), "--scenario", str(tmp_path / "s.yaml")])
    assert result.exit_code == 1
    assert "--scenario: error: plant 'plants_for_tests:Slow' reads no scenario file" in (
        result.output
    )


def test_a_scenario_given_with_the_option_is_checked_before_the_run(tmp_path: Path) -> None:
    spec = _lamp_spec(tmp_path, "scripted")
    bad = tmp_path / "bad.yaml"
    bad.write_text("devices:\n  S1:\n    luxx: {constant: 3.0}\n")
    report = tmp_path / "report.json"
    result = CliRunner().invoke(
        app, ["run", str(spec), "--scenario", str(bad), "--report", str(report)]
    )
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert f"{bad}:3:5: error: " in result.output and "did you mean 'lux'?" in result.output
    assert not report.exists()
