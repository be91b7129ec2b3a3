"""`redcube --help`, `--version` and `redcube COMMAND --help` load only the CLI: the spec
models, the solver, the kinematics, the simulator and the plotting are imported by the
commands that use them."""

from __future__ import annotations

import json
import subprocess
import sys

from tests.conftest import ROOT

HEAVY = ("pinocchio", "z3", "pybullet", "numpy", "cv2", "matplotlib", "yaml", "ray", "rerun")

_PROBE = """
import json, sys
heavy = json.loads(sys.argv[2])
def loaded():
    return sorted(m for m in sys.modules if m.split(".")[0] in heavy)
from redcube.cli.main import app
seen = {"import redcube.cli.main": loaded()}
for argv in json.loads(sys.argv[1]):
    try:
        app(argv, prog_name="redcube")
    except SystemExit:
        pass
    seen[" ".join(["redcube", *argv])] = loaded()
print(json.dumps(seen))
"""


def _loaded(*argvs: list[str]) -> dict[str, list[str]]:
    """The heavy modules loaded after importing the CLI, then after each command in turn
    (in one interpreter, so a module shows from the first command that loads it on)."""
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps(argvs), json.dumps(HEAVY)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_cli_s_help_and_version_load_none_of_the_heavy_libraries() -> None:
    seen = _loaded(
        ["--help"],
        ["--version"],
        ["validate", "--help"],
        ["check", "--help"],
        ["schema", "--help"],
        ["run", "--help"],
        ["diagram", "--help"],
        ["docs", "--help"],
        ["trace", "--help"],
        ["trace", "summary", "--help"],
        ["trace", "plot", "--help"],
        ["sweep", "--help"],
        ["sweep", "run", "--help"],
        ["sweep", "summary", "--help"],
        ["sweep", "paths", "--help"],
    )
    assert len(seen) == 16
    assert {step: mods for step, mods in seen.items() if mods} == {}


def test_validate_loads_what_it_uses_and_not_the_simulator() -> None:
    # `validate` reads the spec (PyYAML) and proves with z3 (so the probe sees modules
    # loaded); the conveyor cell's plant checks its parameters without PyBullet
    seen = _loaded(["validate", "--quiet", str(ROOT / "specs" / "agent_a1.yaml")])
    assert seen["import redcube.cli.main"] == []
    validated = set(list(seen.values())[-1])
    assert {"yaml", "z3"} <= validated
    assert "pybullet" not in validated


def test_python_dash_m_redcube_is_the_redcube_command_and_loads_only_the_cli() -> None:
    # `python -X importtime -m redcube --help` measures the CLI's import cost: the package's
    # own __main__ must answer as `redcube` does, without the heavy libraries
    probe = (
        "import runpy, sys, json\n"
        "sys.argv = ['redcube', '--help']\n"
        "try:\n"
        "    runpy.run_module('redcube', run_name='__main__')\n"
        "except SystemExit as stop:\n"
        "    code = stop.code\n"
        f"heavy = {HEAVY!r}\n"
        "print(json.dumps({'code': code, 'heavy': sorted(m for m in sys.modules"
        " if m.split('.')[0] in heavy)}))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True
    )
    lines = done.stdout.strip().splitlines()
    assert json.loads(lines[-1]) == {"code": 0, "heavy": []}
    assert "Usage: redcube" in done.stdout
    assert "validate" in done.stdout and "run" in done.stdout
