"""Seeing a run of several agents: `redcube run`, `trace summary`, `trace plot` and the Rerun
recording name each subsystem by its agent (a1.c, a2.c), and field paths take AGENT.SUB."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.view import rerun_log
from tests.conftest import SPECS
from tests.view.test_view_rerun import _read

RING = SPECS / "examples" / "token_ring.yaml"


def cli(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, list(args))
    assert "Traceback" not in result.output, result.output
    return result.exit_code, result.output


@pytest.fixture(scope="module")
def ring_run(tmp_path_factory) -> tuple[Path, Path, str]:
    folder = tmp_path_factory.mktemp("ring")
    trace, report = folder / "ring.jsonl", folder / "ring.json"
    code, text = cli(
        "run", str(RING), "--duration", "1", "--trace", str(trace), "--report", str(report)
    )
    assert code == 0, text
    return trace, report, text


def test_the_run_hands_the_token_over_and_its_table_names_the_agents(ring_run) -> None:
    trace, report, text = ring_run
    rows = {line.split()[0]: line.split() for line in text.splitlines() if line[:3] == "a1."}
    rows |= {line.split()[0]: line.split() for line in text.splitlines() if line[:3] == "a2."}
    assert rows["a1.c"][1:3] == ["20", "ms"] and rows["a1.c"][3] == "50"
    assert rows["a2.c"][1:3] == ["30", "ms"] and rows["a2.c"][3] == "34"
    data = json.loads(report.read_text())
    # a1.c keeps the token 3 steps of 20 ms and a2.c 2 steps of 30 ms, and each hand-over
    # waits for the taker's next step: a round trip takes 300 ms (sends at 40, 120, 200,
    # 270, 340 ms ...), so in 1 s the token is passed 13 times, the last time by a1.c at
    # 940 ms and taken by a2.c at 960 ms. The count on the token is the hand-overs made.
    takes = {k: v["selected"]["Take"] for k, v in data["behaviours"].items()}
    assert takes == {"a1.c": 6, "a2.c": 7}
    assert {k: (m["has"], m["token"]) for k, m in data["final_memory"].items()} == {
        "a1.c": (False, 13),
        "a2.c": (True, 13),
    }
    sent = []
    for line in trace.read_text().splitlines():
        record = json.loads(line)
        if record["type"] == "step" and "writes" in record:
            sent.append((record["t_ms"], record["sub"], record["writes"]["y_t"]["token"]))
    assert [n for _, _, n in sent] == list(range(1, 14))
    assert [s for _, s, _ in sent] == ["a1.c", "a2.c"] * 6 + ["a1.c"]  # turn by turn
    assert [t for t, _, _ in sent[:5]] == [40, 120, 200, 270, 340]


def test_trace_summary_names_the_agents(ring_run) -> None:
    trace, _, _ = ring_run
    code, text = cli("trace", "summary", str(trace))
    assert code == 0, text
    lines = text.splitlines()
    assert any(line.startswith("a1.c ") and "20 ms" in line for line in lines)
    assert any(line.startswith("a2.c ") and "30 ms" in line for line in lines)
    assert any(line.startswith("a1.c: Hold 0.000–0.060 s") for line in lines), text


def test_trace_plot_takes_agent_qualified_paths(ring_run, tmp_path: Path) -> None:
    trace, _, _ = ring_run
    out = tmp_path / "ring.png"
    code, text = cli(
        "trace", "plot", str(trace), "--field", "a2.c.memory.token,a1.c.x_t.token",
        "--field", "a1.c.memory.has", "--out", str(out),
    )  # fmt: skip
    assert code == 0, text
    assert f"wrote {out}: a2.c.memory.token, a1.c.x_t.token, a1.c.memory.has" in text
    assert out.stat().st_size > 10_000
    code, text = cli("trace", "plot", str(trace), "--field", "c.memory.token", "--out", str(out))
    assert code == 1
    assert "no subsystem 'c' in the trace" in text and "a1.c" in text


def test_the_default_plot_draws_each_agents_memory(ring_run, tmp_path: Path) -> None:
    trace, _, _ = ring_run
    out = tmp_path / "default.png"
    code, text = cli("trace", "plot", str(trace), "--out", str(out))
    assert code == 0, text
    drawn = text.strip().split(": ", 1)[1].split(", ")
    assert set(drawn) == {
        "a1.c.memory.has",
        "a1.c.memory.token",
        "a2.c.memory.has",
        "a2.c.memory.token",
    }


@pytest.mark.skipif(not rerun_log.rerun_available(), reason="the rerun extra is not installed")
def test_the_recording_puts_each_agents_subsystems_under_the_agent(tmp_path: Path) -> None:
    rrd = tmp_path / "ring.rrd"
    code, text = cli(
        "run", str(RING), "--duration", "0.5", "--rerun", str(rrd),
        "--rerun-field", "a2.c.memory.token,a1.c.x_t.token",
    )  # fmt: skip
    assert code == 0, text
    data = _read(rrd)
    for entity in (
        "/behaviours/a1/c",
        "/behaviours/a2/c",
        "/fields/a2/c/memory/token",
        "/fields/a1/c/x_t/token",
    ):
        assert entity in data, sorted(data)
    states = [s for s in data["/behaviours/a1/c"]["values"]["StateChange:state"] if s]
    assert [s[0] for s in states][:4] == ["Hold", "Wait", "Take", "Hold"]


def test_the_reference_panels_are_drawn_for_each_agent_running_the_reference_design() -> None:
    from redcube.runtime.trace import trace_layout
    from redcube.spec.load import load_spec
    from redcube.view.series import default_panels

    one = trace_layout(load_spec(SPECS / "agent_a1.yaml"))
    panels, changing = default_panels(one)
    assert not changing and [str(r) for p in panels for r in p.refs][0] == "c1.x_e.T_0E_c.z"
    # the same layout as two agents' subsystems, as a system of agents a1 and a2 keys them
    layout = {f"{a}.{k}": v for a in ("a1", "a2") for k, v in one["layout"].items()}
    both, changing = default_panels({"layout": layout})
    assert not changing and len(both) == 2 * len(panels)
    assert [p.title for p in both[: len(panels)]] == [f"a1: {p.title}" for p in panels]
    assert {r.sub for p in both for r in p.refs} == {"a1.c1", "a2.c1"}
