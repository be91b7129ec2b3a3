"""The reference agent on a 7-joint arm: specs/agent_a1_panda.yaml instantiates agent_a1.yaml's
template `picker` unchanged and declares another E1 (a Franka Panda); only the devices'
parameters differ, and every vector of the arm follows its joint count."""

from __future__ import annotations

import copy
import json
from typing import Any

from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.spec.load import check_spec
from redcube.spec.source import load_yaml
from redcube.spec.templates import expanded
from tests.conftest import SPECS

REFERENCE = SPECS / "agent_a1.yaml"
PANDA = SPECS / "agent_a1_panda.yaml"


def _expanded(path) -> dict[str, Any]:
    """The spec as the interpreter reads it, its instances expanded."""
    return copy.deepcopy(expanded(load_yaml(path)).data)


def _without_device_params(data: dict[str, Any]) -> dict[str, Any]:
    out = {k: v for k, v in data.items() if k not in ("name", "description", "templates")}
    out["devices"] = {
        name: {k: v for k, v in device.items() if k != "params"}
        for name, device in data["devices"].items()
    }
    return out


def test_only_the_device_parameters_differ_from_the_reference() -> None:
    reference, panda = _expanded(REFERENCE), _expanded(PANDA)
    assert _without_device_params(panda) == _without_device_params(reference)
    # the agent is the template's body itself, not a copy
    text = PANDA.read_text()
    assert "instance_of: picker" in text and "patch:" not in text and "with:" not in text
    assert panda["devices"]["R1"]["params"] == reference["devices"]["R1"]["params"]
    robot, arm = panda["devices"]["E1"]["params"]["robot"], reference["devices"]["E1"]["params"]
    assert set(panda["devices"]["E1"]["params"]) == set(arm) == {"robot", "container"}
    assert panda["devices"]["E1"]["params"]["container"] == arm["container"]
    assert len(robot["joints"]) == 7 and len(arm["robot"]["joints"]) == 6


def test_the_sizes_follow_the_arm() -> None:
    result = check_spec(PANDA)
    assert result.ok, [d.render() for d in result.errors]
    system = result.system
    assert system.devices["E1"].inputs["m_dp"].vtype.size == 7
    assert system.devices["E1"].outputs["m_c"].vtype.size == 7
    e1 = system.subsystem("e1_1")
    assert e1.memory["theta_p"].vtype.size == 7
    for behaviour in e1.behaviours.values():
        for transition in behaviour.transitions:
            for use in transition.blocks:
                sizes = {
                    t.size
                    for t in [*use.decl.reads.values(), *use.decl.writes.values()]
                    if t.kind == "vector"
                }
                assert sizes <= {7}, use.id


def test_a_short_run_drives_the_panda_to_the_first_cube(tmp_path) -> None:
    """The reference agent runs the 7-joint arm end to end: 7-element motor vectors go to
    the plant and come back, and c1 goes for the first red cube (14.1 s into the short
    scenario's seed 1; the run ends before it is taken). What the Panda bins is measured in
    docs/reference-agent.md, "Another arm"."""
    report, trace = tmp_path / "report.json", tmp_path / "trace.jsonl"
    result = CliRunner().invoke(
        app,
        [
            "run",
            str(PANDA),
            "--scenario",
            str(SPECS / "scenarios" / "short.yaml"),
            "--seed",
            "1",
            "--duration",
            "14.5",
            "--report",
            str(report),
            "--trace",
            str(trace),
            "--quiet",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(report.read_text())
    assert data["behaviours"]["c1"]["selected"]["Pick"] >= 1
    assert data["plant"]["non_targets_binned"] == 0
    commands = [
        json.loads(line)["writes"]["y_E"]["m_dp"]
        for line in trace.read_text().splitlines()
        if '"sub":"e1_1"' in line and '"y_E"' in line
    ]
    assert commands and all(len(m) == 7 for m in commands)
    assert any(any(m) for m in commands)  # the arm was moved
