"""specs/two_arms.yaml: the reference design twice, coordinating through an inter-agent buffer."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.plant.config import CellConfig
from redcube.plants.base import PlantRequest, spec_devices
from redcube.plants.conveyor import cell_config
from redcube.spec.load import load_spec
from tests.conftest import SPECS

TWO = SPECS / "two_arms.yaml"


def _pick(data: dict, agent: str = "a1") -> dict:
    return data["agents"][agent]["subsystems"]["c1"]["behaviours"]["Pick"]


def test_validate_proves_every_subsystem_and_prints_the_inter_agent_buffer() -> None:
    result = CliRunner().invoke(app, ["validate", str(TWO)])
    assert result.exit_code == 0, result.output
    assert "valid: 2 agents, 6 subsystems" in result.output
    assert "a1.c1.y_k -> a2.c1.x_k (p: vector[3] [m]" in result.output
    for sub in ("a1.c1", "a2.c1", "a1.r1_1", "a2.e1_1"):
        assert f"{sub}: initial conditions of" in result.output
    assert "devices E1, E2, R1, R2 fit plant 'conveyor_cell'" in result.output


def test_both_agents_are_the_reference_design_bound_to_their_own_devices() -> None:
    system = load_spec(TWO)
    reference = load_spec(SPECS / "agent_a1.yaml")
    assert sorted(system.agents) == ["a1", "a2"]
    for name, arm, camera in (("a1", "E1", "R1"), ("a2", "E2", "R2")):
        agent = system.agents[name]
        assert set(agent.subsystems) == set(reference.agents["a1"].subsystems)
        assert agent.subsystems["e1_1"].inputs["x_E"].peer == arm
        assert agent.subsystems["r1_1"].inputs["x_R"].peer == camera
        for sub in ("e1_1", "r1_1"):
            assert set(agent.subsystems[sub].behaviours) == set(
                reference.agents["a1"].subsystems[sub].behaviours
            )


def _blocks(transition) -> list[tuple]:
    """Each block's call, parameters and inputs; a parameter read from a device (each agent
    reads its own arm's robot description) by the name it is read as."""
    return [
        (
            b.call,
            repr(
                {k: "device parameter" if k in b.device_params else v for k, v in b.params.items()}
            ),
            repr(dict(b.inputs)),
        )
        for b in transition.blocks
    ]


def test_the_patched_picks_are_the_reference_s_with_only_the_coordination_added() -> None:
    """The patches add to Pick, item by item; what they do not add is agent_a1.yaml's."""
    reference = load_spec(SPECS / "agent_a1.yaml").agents["a1"].subsystems["c1"]
    system = load_spec(TWO)
    ref = {tr.target: tr for tr in reference.behaviours["Pick"].transitions}
    for agent, added, renamed in (
        ("a1", {"y_k": ["claim_in_world"]}, {}),
        (
            "a2",
            {"y_e": ["yield_to_claim"], "memory": ["give_up_yielded"]},
            {"give_up": "give_up_k", "closing": "closing_k", "track_n": "n_k"},
        ),
    ):
        c1 = system.agents[agent].subsystems["c1"]
        assert set(c1.behaviours) == set(reference.behaviours)
        pick = {tr.target: tr for tr in c1.behaviours["Pick"].transitions}
        assert set(pick) == set(ref) | set(added)
        for target, tr in pick.items():
            new = [b.call.split(":")[1] for b in tr.blocks[len(ref.get(target, tr).blocks) :]]
            if target not in ref:
                assert [b.call.split(":")[1] for b in tr.blocks] == added[target]
                continue
            assert _blocks(tr)[: len(ref[target].blocks)] == _blocks(ref[target])
            assert new == added.get(target, [])
            expected = {k: repr(v) for k, v in ref[target].assigns.items()}
            got = {k: repr(v) for k, v in tr.assigns.items()}
            for key in renamed if target == "memory" else ():
                assert renamed[key] in got.pop(key)
                expected.pop(key)
            assert got == expected
        assert pick["y_e"].when_text == ("not yielded" if agent == "a2" else None)


def test_a_short_two_arm_run_reports_both_arms(tmp_path) -> None:
    report = tmp_path / "report.json"
    result = CliRunner().invoke(
        app, ["run", str(TWO), "--duration", "2.5", "--report", str(report), "--quiet"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(report.read_text())
    assert {"a1.c1", "a1.e1_1", "a1.r1_1", "a2.c1", "a2.e1_1", "a2.r1_1"} <= set(data["subsystems"])
    plant = data["plant"]
    assert set(plant["arms"]) == {"E1", "E2"} and set(plant["cameras"]) == {"R1", "R2"}
    assert plant["cameras"]["R2"]["render"] == "composited" and plant["cameras"]["R2"]["frames"] > 0
    assert plant["arm_collisions"]["count"] == 0 and plant["taken_by_two_arms"] == 0
    assert data["behaviours"]["a1.c1"]["selected"].get("Pick", 0) >= 1  # a1 saw a cube


def test_the_diagram_and_the_description_show_both_agents_and_their_link(tmp_path) -> None:
    drawn = CliRunner().invoke(
        app, ["diagram", str(TWO), "--view", "system", "-f", "mermaid", "--out", str(tmp_path)]
    )
    assert drawn.exit_code == 0, drawn.output
    system = (tmp_path / "system.mmd").read_text()
    assert "agent a1" in system and "agent a2" in system
    assert 'n_agent_a1 ==>|"c1.y_k → c1.x_k' in system and "n_dev_R2 --> n_agent_a2" in system
    out = tmp_path / "two_arms.md"
    described = CliRunner().invoke(app, ["docs", str(TWO), "-o", str(out)])
    assert described.exit_code == 0, described.output
    text = out.read_text()
    assert "1 inter-agent buffer" in text
    assert "`a2`: an instance of the agent template `picker`" in text
    assert "`subsystems.c1.behaviours.Pick.transitions.2` (added)" in text
    # a2's yielding block comes after the reference's blocks of that transition
    pick = load_spec(SPECS / "agent_a1.yaml").agents["a1"].subsystems["c1"].behaviours["Pick"]
    added = len(pick.transitions[0].blocks)
    assert f"`subsystems.c1.behaviours.Pick.transitions.0.blocks.{added}` (added)" in text


def _params(agent, behaviour: str, call: str) -> dict:
    c1 = agent.subsystems["c1"]
    return next(
        dict(b.params)
        for tr in c1.behaviours[behaviour].transitions
        for b in tr.blocks
        if b.call.endswith(call)
    )


def _cell(system) -> CellConfig:
    """The cell the plant builds for a spec: its parameters and its devices'."""
    request = PlantRequest(params=system.plant.params, devices=spec_devices(system.devices))
    return cell_config(request)


def test_each_agent_reads_the_poses_of_its_own_devices_written_once() -> None:
    """The camera's and the container's poses are written once (agent_a1.yaml's c1 reads
    them from the devices, and two_arms.yaml gives each only once, an alias for the other
    arm), and each agent's c1 reads those of its own devices, in its own frame 0."""
    system = load_spec(TWO)
    text = TWO.read_text()
    assert text.count("[-0.25, 0.40, 0.55]") == 1 and text.count("[0.35, -0.15, 0.0]") == 1
    assert "T_0_C" not in text and "T_0_P" not in text
    for agent, arm, camera in (("a1", "E1", "R1"), ("a2", "E2", "R2")):
        c1 = system.agents[agent].subsystems["c1"]
        assert c1.memory["T_0_C"].device_param == f"{camera}'s pose"
        assert c1.memory["T_0_P"].device_param == f"{arm}'s container.pose"
        (measure,) = (
            system.agents[agent].subsystems["r1_1"].behaviours["Measure"].transitions[1].blocks
        )
        assert measure.device_params["T_0_C"] == f"{camera}'s pose"
    params = system.devices["R2"].params
    assert params["frame"] == "E2" and params["pose"] == system.devices["R1"].params["pose"]
    # each arm's base too: the plant places the arm by its device's `base`, and the agent's
    # coordination reads the same parameter (a2's claims put in its frame 0 through it)
    assert text.count("1.2, 0.0, 0.0") == 1 and "base:" not in text.split("devices:")[0]
    for agent, arm, call in (("a1", "E1", "claim_in_world"), ("a2", "E2", "yield_to_claim")):
        c1 = system.agents[agent].subsystems["c1"]
        (block,) = (
            b
            for tr in c1.behaviours["Pick"].transitions
            for b in tr.blocks
            if b.call.endswith(call)
        )
        assert block.device_params["T_W_0"] == f"{arm}'s base"
    layout = _cell(system).arm_layout()
    assert layout["E2"][0].base.xyz == pytest.approx([1.2, 0.0, 0.0])
    assert layout["E1"][0].base.xyz == pytest.approx([0.0, 0.0, 0.0])


def test_each_arm_stands_to_its_part_of_the_belt_as_the_one_arm_cell_s_and_they_are_apart() -> None:
    """The layout: each arm's camera and container where agent_a1.yaml's are from its base,
    the belt from where the one-arm cell's starts to at least as far past E2 as that one's
    ends past its arm, and a2's part of the belt (from its camera's view on) past a1's
    container and at least 0.30 m past the farthest a1 follows a cube, so the arms cannot
    meet (with E2 at 0.9 m and a2 taking cubes from 0.60 m, 0.20 m past it, they met 13
    times in five runs of dense.yaml)."""
    system = load_spec(TWO)
    cfg = _cell(system)
    one = _cell(load_spec(SPECS / "agent_a1.yaml"))
    layout = cfg.arm_layout()
    a1_box = layout["E1"][1]
    base = {name: np.asarray(arm.base.xyz) for name, (arm, _) in layout.items()}
    reference = load_spec(SPECS / "agent_a1.yaml").agents["a1"]
    camera_0 = reference.subsystems["c1"].memory["T_0_C"].init.translation
    box_0 = reference.subsystems["c1"].memory["T_0_P"].init.translation
    for arm, camera in (("E1", "R1"), ("E2", "R2")):
        pose = np.asarray(cfg.camera_layout()[camera].pose.xyz)
        assert pose - base[arm] == pytest.approx(camera_0)
        box = np.asarray(layout[arm][1].pose.xyz)
        assert box - base[arm] == pytest.approx(box_0)
        assert box_0 == pytest.approx(np.asarray(one.container.pose.xyz))
    a2 = system.agents["a2"]
    assert _params(a2, "Pick", "yield_to_claim")["T_W_0"]["xyz"] == pytest.approx(base["E2"])
    start = lambda belt: belt.pose.xyz[0] - belt.length / 2  # noqa: E731
    end = lambda belt: belt.pose.xyz[0] + belt.length / 2  # noqa: E731
    assert start(cfg.belt) == pytest.approx(start(one.belt))
    assert end(cfg.belt) - base["E2"][0] >= end(one.belt)
    x_max = _params(system.agents["a1"], "Pick", "pick_status")["x_max"]
    view_start = _params(a2, "Idle", "clear_the_view")["view_min"][0]
    a2_part = base["E2"][0] + view_start
    a1_box_wall = a1_box.pose.xyz[0] + a1_box.inner_size[0] / 2 + a1_box.wall_thickness
    assert a2_part - x_max >= 0.30 and a2_part > a1_box_wall
