"""The reference agent on a camera that loses frames: a lost frame only means no measurement.

The seed's r1_1 measured whatever image x_R held, in every step: a lost first frame left
x_R never written and stopped the run at t = 0 (7 of these 20 seeds), and a frame lost
later had the previous image measured again, stamped with the new time. Now r1_1 measures
only a new image (`Measure`, on new(x_R)) and otherwise waits (`Wait`).

Each seed runs the first 2.5 s of the short scenario with `camera.dropout: 0.3`, in this
process through the Python API (20 CLI start-ups would cost more than the runs): the first
frames, where the fault lived, and the first red cubes coming into view (from 2.2 s).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from redcube.runtime.session import RunOptions, run_system
from redcube.spec.load import load_spec
from tests.conftest import SPECS

SEEDS = range(1, 21)
DROPOUT = 0.3
DURATION_S = 2.5


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[int, tuple[dict, list[dict]]]:
    """Seed -> (report, r1_1's step records) of each run."""
    tmp = tmp_path_factory.mktemp("dropout")
    scenario = tmp / "dropout.yaml"
    short = (SPECS / "scenarios" / "short.yaml").read_text(encoding="utf-8")
    scenario.write_text(short + f"camera:\n  dropout: {DROPOUT}\n", encoding="utf-8")
    system = load_spec(SPECS / "agent_a1.yaml")
    out = {}
    for seed in SEEDS:
        trace = tmp / f"trace_{seed}.jsonl"
        options = RunOptions(seed=seed, duration_s=DURATION_S, scenario=scenario, trace=trace)
        report = run_system(system, options).report
        out[seed] = (report, receptor_steps(trace))
    return out


def receptor_steps(trace: Path) -> list[dict]:
    records = (json.loads(line) for line in trace.read_text(encoding="utf-8").splitlines())
    return [r for r in records if r["type"] == "step" and r["sub"] == "r1_1"]


def test_no_run_ends_with_an_error(runs):
    failed = {
        seed: report["message"]
        for seed, (report, _) in runs.items()
        if report["outcome"] != "duration"
    }
    assert not failed


def test_the_lost_first_frames_are_among_them(runs):
    """The runs cover the fault: some seeds lose the very first frame."""
    first_lost = [seed for seed, (_, steps) in runs.items() if steps[0]["behaviour"] == "Wait"]
    assert len(first_lost) >= 3, first_lost


def test_each_step_measures_a_new_image_or_waits(runs):
    steps = [s for _, (_, subs) in runs.items() for s in subs]
    assert len(steps) == len(SEEDS) * math.ceil(DURATION_S * 1000 / 40)  # from t = 0 on
    assert all(s["selected"] and s["ended"] for s in steps), "one step per behaviour"
    waits = [s for s in steps if s["behaviour"] == "Wait"]
    assert all("consumed" not in s and "writes" not in s for s in waits)
    measures = [s for s in steps if s["behaviour"] == "Measure"]
    assert all(s["consumed"] == ["x_R"] for s in measures)
    assert 0.2 < len(waits) / len(steps) < 0.4  # the scenario's 0.3


def test_a_measurement_is_stamped_with_the_time_of_its_image(runs):
    sent = [s for _, (_, subs) in runs.items() for s in subs if "y_c" in s.get("writes", {})]
    assert len({s["t_ms"] for s in sent}) >= 3, "red cubes were seen"
    assert all(s["writes"]["y_c"]["t_img"] == s["t_ms"] / 1000 for s in sent)
