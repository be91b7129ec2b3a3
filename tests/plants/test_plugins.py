"""Plants and block libraries from installed packages (entry points), and files beside a
spec that import each other."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.plants import plant_for, plant_names
from redcube.spec.bindings import BindingError, resolve_binding

PLANT = '''
from redcube.plants import Plant, channel, effector, receptor


class Lamp(Plant):
    """A porch lamp and a light sensor that it does not light: night, 5 lx, all the time."""

    devices = {
        "L1": effector({"on": channel("bool")}),
        "S1": receptor({"lux": channel("float", "lx")}),
    }

    def __init__(self, request):
        super().__init__(request)
        self.on, self.switches = False, 0

    def sense(self, device):
        return {"lux": 5.0}

    def actuate(self, device, values):
        self.switches += values["on"] != self.on
        self.on = values["on"]

    def advance(self, ms):
        pass

    def summary(self):
        return {"switches": self.switches}
'''

BLOCKS = '''
from redcube.blocks import transition_block


@transition_block(reads={"lux": "float"}, writes={"on": "bool"}, params=("below",))
def dark(lux, below=50.0):
    """Light the lamp while the room is dark."""
    return {"on": lux < below}
'''

SPEC = """
redcube: 1
name: lamp
plant: {model: lamp}
devices:
  L1:
    kind: real_effector
    period_ms: 100
    inputs: {on: {type: bool}}
  S1:
    kind: real_receptor
    period_ms: 100
    outputs: {lux: {type: float, unit: lx}}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        inputs: {x: {from: r.y}}
        outputs: {y: {to: e.x, fields: {on: {type: bool}}}}
        behaviours:
          Wait: {initial: not new(x), terminal: true}
          Decide:
            initial: new(x)
            terminal: true
            transitions:
              - target: y
                blocks: [{call: CALL, in: {lux: x.lux}}]
                set: {on: on}
      r:
        kind: virtual_receptor
        period_ms: 100
        inputs: {x: {from: S1}}
        outputs: {y: {to: c.x, fields: {lux: {type: float, unit: lx}}}}
        behaviours:
          Sense:
            initial: true
            terminal: false
            transitions: [{target: y, set: {lux: x.lux}}]
      e:
        kind: virtual_effector
        period_ms: 100
        inputs: {x: {from: c.y}}
        outputs: {y: {to: L1}}
        behaviours:
          Idle: {initial: not new(x), terminal: true}
          Drive:
            initial: new(x)
            terminal: true
            transitions: [{target: y, set: {on: x.on}}]
"""


@pytest.fixture
def mylab(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An installed package `mylab` that declares a plant and a block library, and an
    installed package `otherlib` that declares nothing."""
    site = tmp_path / "site"
    (site / "mylab").mkdir(parents=True)
    (site / "mylab" / "__init__.py").write_text("")
    (site / "mylab" / "plants.py").write_text(PLANT)
    (site / "mylab" / "blocks.py").write_text(BLOCKS)
    (site / "otherlib").mkdir()
    (site / "otherlib" / "__init__.py").write_text(BLOCKS)
    info = site / "mylab-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: mylab\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        "[redcube.plants]\nlamp = mylab.plants:Lamp\n\n[redcube.blocks]\nmylab = mylab.blocks\n"
    )
    monkeypatch.syspath_prepend(str(site))
    return tmp_path


def test_an_installed_plant_is_found_by_its_name(mylab: Path) -> None:
    assert plant_names()["lamp"] == "mylab.plants:Lamp"
    assert plant_for("lamp", None).__name__ == "Lamp"
    assert plant_for("mylab.plants:Lamp", None).__name__ == "Lamp"


def test_a_declared_block_library_is_allowed_and_others_are_not(mylab: Path) -> None:
    fn, decl = resolve_binding("mylab.blocks:dark", None)
    assert fn(lux=10.0) == {"on": True} and decl.params == {"below": 50.0}
    with pytest.raises(BindingError, match="module 'otherlib' is not a block module"):
        resolve_binding("otherlib:dark", None)


def test_a_spec_runs_on_an_installed_plant_with_installed_blocks(mylab: Path) -> None:
    spec = mylab / "lamp.yaml"
    spec.write_text(SPEC.replace("CALL", "mylab.blocks:dark"))
    report = mylab / "report.json"
    result = CliRunner().invoke(
        app, ["run", str(spec), "--duration", "1", "--report", str(report), "-q"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(report.read_text())
    assert data["plant"] == {"model": "lamp", "switches": 1}  # dark: on once


def test_files_beside_the_spec_import_each_other(tmp_path: Path) -> None:
    (tmp_path / "thresholds.py").write_text("DARK_BELOW = 50.0\n")
    (tmp_path / "lampblocks.py").write_text(
        textwrap.dedent(
            """
            from redcube.blocks import transition_block
            from thresholds import DARK_BELOW
            import lampplant


            @transition_block(reads={"lux": "float"}, writes={"on": "bool"})
            def dark(lux):
                return {"on": lux < DARK_BELOW}
            """
        )
    )
    (tmp_path / "lampplant.py").write_text(PLANT)
    spec = tmp_path / "lamp.yaml"
    text = SPEC.replace("CALL", "lampblocks:dark").replace("model: lamp", "model: lampplant:Lamp")
    spec.write_text(text)
    report = tmp_path / "report.json"
    result = CliRunner().invoke(app, ["run", str(spec), "--duration", "1", "--report", str(report)])
    assert result.exit_code == 0, result.output
    assert json.loads(report.read_text())["plant"]["switches"] == 1


def test_a_file_named_like_a_standard_module_is_refused(tmp_path: Path) -> None:
    (tmp_path / "json.py").write_text(BLOCKS)
    with pytest.raises(BindingError, match="has the name of a standard Python module"):
        resolve_binding("json:dark", tmp_path)
