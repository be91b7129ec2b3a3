"""A campaign over a system of several agents: override paths and table columns name each
subsystem by its agent (AGENT.SUB), so two agents' subsystems `c` stay apart."""

from __future__ import annotations

import csv
import json

import pytest

from redcube.campaign.overrides import listing, read_sets
from redcube.errors import SpecError
from redcube.spec.source import load_yaml
from tests.campaign.test_sweep_cli import reports, sweep
from tests.conftest import SPECS

RING = SPECS / "examples" / "token_ring.yaml"


def test_override_paths_name_the_agent():
    data = load_yaml(RING).data
    (o,) = read_sets(["a2.c.period_ms=40"], data)
    assert o.targets == (("agents", "a2", "subsystems", "c", "period_ms"),)
    (o,) = read_sets(["a1.c.memory.hold=5"], data)
    assert o.targets == (("agents", "a1", "subsystems", "c", "memory", "hold", "init"),)
    paths = [p for p, _ in listing(data)]
    assert "a1.c.period_ms" in paths and "a2.c.period_ms" in paths
    assert "a2.c.memory.hold" in paths and "c.period_ms" not in paths
    with pytest.raises(SpecError, match="'c' is neither a subsystem"):
        read_sets(["c.period_ms=40"], data)  # which agent's c?


def test_a_grid_over_one_agents_period_and_the_tables(tmp_path):
    out = tmp_path / "ring"
    code, text = sweep(
        str(RING), "--grid", "a2.c.period_ms=30,40", "--set", "a1.c.memory.hold=2",
        "--duration", "1", "--out", str(out),
    )  # fmt: skip
    assert code == 0, text
    found = reports(out)
    assert len(found) == 2
    periods = sorted(r["subsystems"]["a2.c"]["period_ms"] for r in found.values())
    assert periods == [30, 40]
    assert all(r["final_memory"]["a1.c"]["hold"] == 2 for r in found.values())
    assert all(r["subsystems"]["a1.c"]["period_ms"] == 20 for r in found.values())
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    for column in ("p99_ms.a1.c", "p99_ms.a2.c", "a2.c.period_ms"):
        assert all(r[column] != "" for r in rows), column
    md = (out / "summary.md").read_text()
    assert "a1.c" in md and "a2.c" in md
    job = json.loads(next((out / "jobs").rglob("*.json")).read_text())
    assert set(job["behaviours"]) == {"a1.c", "a2.c"}
