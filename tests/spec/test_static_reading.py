"""Checking runs no code of the user's: blocks and plants beside a spec are read from their
source; only `redcube run` imports them."""

from __future__ import annotations

import inspect
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import redcube.agents.a1.control as a1_control
import redcube.agents.a1.effector as a1_effector
import redcube.agents.a1.grasp as a1_grasp
import redcube.agents.a1.receptor as a1_receptor
import redcube.agents.a1.tracking as a1_tracking
import redcube.agents.examples.traffic_light as traffic_light
from redcube.blocks import declaration
from redcube.cli.main import app
from redcube.spec.bindings import BindingError, resolve_binding
from redcube.spec.static import CodeDefault, StaticError, read_block, read_plant

HOSTILE = '''
import pathlib, subprocess, sys
pathlib.Path(__file__).with_name("imported.txt").write_text("ran")
HERE = str(pathlib.Path(__file__).parent)
subprocess.Popen([sys.executable, "-c", "open('SPAWNED', 'w').write('x')"], cwd=HERE)
sys.exit(0)

from redcube.blocks import transition_block
from redcube.plants import Plant, channel, effector, receptor


@transition_block(reads={"x": "int"}, writes={"y": "int"}, params=("k",))
def scale(x, k=2):
    """Multiply by k."""
    return {"y": k * x}


class Lamp(Plant):
    devices = {
        "L1": effector({"on": channel("bool")}),
        "S1": receptor({"lux": channel("float", "lx")}),
    }
'''

SPEC = """
redcube: 1
name: hostile
plant: {model: hostile:Lamp}
devices:
  L1: {kind: real_effector, period_ms: 10, inputs: {on: {type: bool}}}
  S1: {kind: real_receptor, period_ms: 10, outputs: {lux: {type: float, unit: lx}}}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory: {n: {type: int, init: 1}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: memory
                blocks: [{call: "hostile:scale", in: {x: n}}]
                set: {n: y}
"""


@pytest.mark.parametrize("command", ["validate", "diagram", "docs"])
def test_checking_imports_nothing_beside_the_spec(tmp_path: Path, command: str) -> None:
    (tmp_path / "hostile.py").write_text(HOSTILE)
    spec = tmp_path / "hostile.yaml"
    spec.write_text(SPEC)
    args = [command, str(spec)]
    if command == "diagram":
        args += ["--out", str(tmp_path / "out")]
    if command == "docs":
        args += ["-o", str(tmp_path / "out.md")]
    before = set(sys.modules)
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert not (tmp_path / "imported.txt").exists() and not (tmp_path / "SPAWNED").exists()
    assert not any("hostile" in m for m in set(sys.modules) - before)


def test_run_imports_the_files_and_says_so_in_the_docs(tmp_path: Path) -> None:
    (tmp_path / "hostile.py").write_text(HOSTILE.replace("sys.exit(0)\n", ""))
    spec = tmp_path / "hostile.yaml"
    spec.write_text(SPEC)
    result = CliRunner().invoke(app, ["run", str(spec), "--duration", "0.05"])
    assert (tmp_path / "imported.txt").read_text() == "ran"
    assert result.exit_code == 1  # the Lamp has no sense(): a fault of its code, reported
    assert "Lamp raised NotImplementedError" in result.output and "Traceback" not in result.output
    doc = (Path(__file__).resolve().parents[2] / "docs" / "spec-reference.md").read_text()
    assert "validate`, `diagram` and `docs` run no code of yours" in doc


@pytest.mark.parametrize(
    "module", [a1_control, a1_effector, a1_receptor, a1_grasp, a1_tracking, traffic_light]
)
def test_reading_a_block_from_source_gives_the_decorator_s_declaration(module) -> None:
    path = Path(inspect.getsourcefile(module))
    blocks = {n: v for n, v in vars(module).items() if declaration(v) is not None}
    assert blocks
    for name, fn in blocks.items():
        static = read_block(path, name)
        real = declaration(fn)
        assert static is not None
        defaults = {k: v for k, v in static.params.items() if not isinstance(v, CodeDefault)}
        assert (static.name, static.reads, static.writes, static.latex, static.doc) == (
            real.name,
            real.reads,
            real.writes,
            real.latex,
            real.doc,
        )
        assert set(static.params) == set(real.params)
        assert all(real.params[k] == v for k, v in defaults.items())


def test_a_block_imported_from_a_sibling_file_is_found(tmp_path: Path) -> None:
    (tmp_path / "impl.py").write_text(HOSTILE)
    (tmp_path / "facade.py").write_text("from impl import scale\n")
    fn, decl = resolve_binding("facade:scale", tmp_path, load=False)
    assert fn is None and decl.name == "scale" and decl.params == {"k": 2}


@pytest.mark.parametrize(
    ("source", "message"),
    [
        (
            "from redcube.blocks import transition_block\nR = {'x': 'int'}\n"
            "@transition_block(reads=R, writes={'y': 'int'})\ndef f(x):\n    return {'y': x}\n",
            "block 'f': the argument 'reads' is not a literal",
        ),
        (
            "from redcube.blocks import transition_block\n"
            "@transition_block(reads={'x': 'int'}, writes={'y': 'int'})\ndef f(x, z):\n    pass\n",
            "block f: parameters ['x', 'z'] must be exactly the declared reads and params ['x']",
        ),
        ("def f(:\n", "syntax error"),
    ],
)
def test_a_block_validate_cannot_read_is_a_clear_error(
    tmp_path: Path, source: str, message: str
) -> None:
    (tmp_path / "mine.py").write_text(source)
    with pytest.raises(BindingError, match="block 'mine:f'") as info:
        resolve_binding("mine:f", tmp_path, load=False)
    assert message in info.value.message


def test_a_plant_computing_its_devices_in_code_is_deferred_to_the_run(tmp_path: Path) -> None:
    (tmp_path / "p.py").write_text(
        "from redcube.plants import Plant\nclass P(Plant):\n"
        "    @classmethod\n    def declare_devices(cls, params, spec_devices):\n        return {}\n"
    )
    found = read_plant(tmp_path / "p.py", "P")
    assert found is not None and found.devices is None
    assert found.code_methods == ("declare_devices",)
    (tmp_path / "q.py").write_text(
        "from redcube.plants import Plant, receptor, channel\nimport os\n"
        "class Q(Plant):\n    devices = {'S1': receptor({'v': channel(os.getcwd())})}\n"
    )
    with pytest.raises(StaticError, match="devices calls getcwd"):
        read_plant(tmp_path / "q.py", "Q")


@pytest.mark.parametrize("call", ["redcube.cli.__main__:app", "_secret:f", "pkg._impl:f"])
def test_private_modules_are_refused(tmp_path: Path, call: str) -> None:
    with pytest.raises(BindingError, match="is private"):
        resolve_binding(call, tmp_path, load=False)
