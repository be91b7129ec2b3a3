"""A problem the plant finds only when the run starts (with the scenario the run is given) is
located in the spec as validate would locate it: a device a template declares at the
template's device, the instance named, not at the top of the file."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from redcube.cli.main import app

PLANT = '''
from redcube.plants import Plant, Problem, channel, effector


class Picky(Plant):
    """Serves its lamp every 100 ms, but not with the scenario a run may be given."""

    devices = {"L1": effector({"on": channel("bool")}, periods=(100,))}
    accepts_scenario = True

    @classmethod
    def check(cls, request):
        if request.scenario is None:
            return []
        return [Problem(("devices", "L1", "period_ms"), "too fast for this scenario",
                        hint="period_ms: 200")]

    def advance(self, ms):
        pass
'''

SPEC = """redcube: 1
name: u
plant: {model: picky:Picky}
templates:
  lamp_agent:
    meaning: an agent with the lamp it declares
    params: {}
    devices:
      L1:
        kind: real_effector
        period_ms: 100
        inputs:
          on: {type: bool}
    agent:
      subsystems:
        c:
          kind: control
          period_ms: 100
          behaviours:
            Run: {initial: true, terminal: false}
agents:
  a:
    instance_of: lamp_agent
    with: {}
"""


def test_a_template_device_refused_at_run_is_located_at_the_template(tmp_path: Path) -> None:
    (tmp_path / "picky.py").write_text(PLANT, encoding="utf-8")
    spec = tmp_path / "u.yaml"
    spec.write_text(SPEC, encoding="utf-8")
    (tmp_path / "s.yaml").write_text("{}\n", encoding="utf-8")
    runner = CliRunner()
    assert runner.invoke(app, ["validate", str(spec)]).exit_code == 0
    result = runner.invoke(app, ["run", str(spec), "--scenario", str(tmp_path / "s.yaml")])
    assert result.exit_code == 1 and "Traceback" not in result.output, result.output
    assert (f"{spec}:11:20: error: too fast for this scenario (in instance a ({spec}:22:3))"
            in result.output), result.output
    assert "nothing was run" in result.output
