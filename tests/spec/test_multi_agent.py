"""Systems of several agents: subsystems named by key, inter-agent buffers in the IR and in
validate's output, and time steps read through AGENT.SUBSYSTEM."""

from __future__ import annotations

from pathlib import Path

from spec_corpus import GOOD
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.spec import ir
from redcube.spec.check import inter_agent_buffers, linked_controls
from redcube.spec.load import check_spec, load_spec

TWO = GOOD / "two_counters.yaml"
MINIMAL = GOOD / "minimal.yaml"


def test_two_agents_may_each_have_a_subsystem_c_and_keys_tell_them_apart() -> None:
    system = load_spec(TWO)
    assert [s.key for s in system.subsystems()] == ["a1.c", "a1.ticker", "a2.c", "a2.show"]
    assert system.subsystem("a2.c").agent == "a2"
    assert system.subsystem("a2.c").period_ms == 40
    assert set(system.agents["a1"].subsystems) == {"c", "ticker"}
    assert set(system.agents["a2"].subsystems) == {"c", "show"}


def test_inter_agent_buffers_carry_the_peer_agent_and_key() -> None:
    system = load_spec(TWO)
    out = system.subsystem("a1.c").outputs["out_x"]
    assert (out.peer, out.peer_agent, out.peer_key, out.peer_buffer) == ("c", "a2", "a2.c", "in_x")
    back = system.subsystem("a2.c").inputs["in_x"]
    assert (back.peer_agent, back.peer_key, back.peer_buffer) == ("a1", "a1.c", "out_x")
    assert list(back.fields) == ["n"]  # declared at the other end only
    ticks = system.subsystem("a1.c").inputs["x_ticks"]
    assert (ticks.peer_agent, ticks.peer_key) == ("a1", "a1.ticker")
    lamp = system.subsystem("a2.show").outputs["lamp_cmd"]
    assert (lamp.peer, lamp.peer_agent, lamp.peer_key, lamp.peer_buffer) == (
        "lamp",
        None,
        None,
        None,
    )
    links = [(s.key, b.name) for s, b in inter_agent_buffers(system)]
    assert links == [("a1.c", "out_x"), ("a2.c", "out_x")]
    assert [(a.key, b.key) for a, b in linked_controls(system)] == [("a1.c", "a2.c")]


def test_single_agent_keys_are_the_names() -> None:
    system = load_spec(MINIMAL)
    for s in system.subsystems():
        assert s.key == s.name
        for b in [*s.inputs.values(), *s.outputs.values()]:
            if b.peer_is_device:
                assert (b.peer_agent, b.peer_key) == (None, None)
            else:
                assert (b.peer_agent, b.peer_key) == (s.agent, b.peer)
    assert inter_agent_buffers(system) == []


def test_period_ratio_and_travel_read_the_right_agents_subsystem() -> None:
    system = load_spec(TWO)
    assert system.subsystem("a1.c").memory["ratio"].init == 2  # bare c: its own agent's
    assert system.subsystem("a2.c").memory["slower"].init == 2  # a2.c / a1.c = 40 / 20
    assert system.assumptions["speed"].travel_per_step == ("a1.ticker",)
    facts = "\n".join(map(str, system.facts))
    assert "a1.c.ratio = 2 = a1.c step / a1.ticker step" in facts
    assert "a2.c.slower = 2 = a2.c step / a1.c step" in facts
    assert "a1.c step / a2.c step = 1/2 (agents linked by buffers)" in facts
    assert "5 mm per a1.ticker step (10 ms)" in facts


def test_validate_proves_each_subsystem_and_prints_the_inter_agent_buffers() -> None:
    result = CliRunner().invoke(app, ["validate", str(TWO)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == f"{TWO}: valid: 2 agents, 4 subsystems, 7 behaviours, 2 blocks"
    assert lines[1:4] == [
        "  inter-agent buffers (2):",
        "    a1.c.out_x -> a2.c.in_x (n: int)",
        "    a2.c.out_x -> a1.c.in_x (n: int)",
    ]
    for key, names in [
        ("a1.c", "Send, Take"),
        ("a1.ticker", "Tick"),
        ("a2.c", "Idle, Answer"),
        ("a2.show", "Idle, Show"),
    ]:
        assert f"  {key}: initial conditions of {names} are mutually exclusive" in result.output
    assert "warning" not in result.output


def test_validate_quiet_prints_no_buffers() -> None:
    result = CliRunner().invoke(app, ["validate", "-q", str(TWO)])
    assert result.exit_code == 0
    assert result.output.strip().splitlines() == [
        f"{TWO}: valid: 2 agents, 4 subsystems, 7 behaviours, 2 blocks"
    ]


def test_a_proof_failure_names_the_subsystem_by_key(tmp_path: Path) -> None:
    idle = "Idle:\n            initial: not new(in_x)"
    text = TWO.read_text().replace(idle, "Idle:\n            initial: true")
    assert text != TWO.read_text()
    spec = tmp_path / "overlap.yaml"
    spec.write_text(text)
    result = check_spec(spec)
    messages = [d.message for d in result.errors]
    assert messages == [
        "initial conditions of Idle and Answer in a2.c are not mutually exclusive: "
        "both hold when new(in_x) = true"
    ], messages


def test_the_order_agents_are_listed_in_changes_no_fact(tmp_path: Path) -> None:
    import yaml

    data = yaml.safe_load(TWO.read_text())
    data["agents"] = dict(reversed(list(data["agents"].items())))
    swapped = tmp_path / "swapped.yaml"
    swapped.write_text(yaml.safe_dump(data, sort_keys=False))
    before, after = check_spec(TWO), check_spec(swapped)
    assert before.ok and after.ok
    assert before.system is not None and after.system is not None
    assert [s.key for s in after.system.subsystems()] == ["a2.c", "a2.show", "a1.c", "a1.ticker"]

    def facts(system: ir.System) -> list[str]:
        """The facts, the steps of the time line as a set (it lists them in order)."""
        out = []
        for f in map(str, system.facts):
            if f.startswith("time: "):
                head, steps, devices = f.split("; ")
                f = f"{head}; {sorted(steps.split(', '))}; {devices}"
            out.append(f.replace("a2.c step / a1.c step = 2", "a1.c step / a2.c step = 1/2"))
        return sorted(out)

    assert facts(before.system) == facts(after.system)
    assert {(s.key, b.name, b.peer_key) for s, b in inter_agent_buffers(before.system)} == {
        (s.key, b.name, b.peer_key) for s, b in inter_agent_buffers(after.system)
    }
