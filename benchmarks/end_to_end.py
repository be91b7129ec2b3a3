"""The reference agent's speed against the plant alone, side by side in one run.

Plant alone: the conveyor cell stepped at 1 kHz with a camera frame every 40 ms and the
arm holding its home pose (what the plant must do whatever the agent). End to end:
`specs/agent_a1.yaml` run by the interpreter against the same cell, scenario and seed for
the same simulated time. The two alternate, round after round, so drift in the machine's
speed hits both; the figure to judge is the ratio of their real-time factors. Also printed:
each subsystem's p50 / p99 / max step compute (the receptor's excludes the rendering, which
is the plant's) against the budgets: e1_1 p99 <= 0.2 ms, c1 p99 <= 1 ms, r1_1 p99 <= 8 ms.

Run: python benchmarks/end_to_end.py [--seconds 20] [--rounds 3] [--scenario FILE]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BUDGET_P99_MS = {"e1_1": 0.2, "c1": 1.0, "r1_1": 8.0}


def plant_alone(seconds: float, scenario: Path, seed: int) -> float:
    """Real-time factor of the cell alone: physics at 1 kHz, camera at 25 Hz."""
    from redcube.plant import CellConfig, ConveyorCell, load_scenario
    from redcube.runtime.plants import cell_params
    from redcube.spec.load import load_spec

    config = CellConfig.model_validate(cell_params(load_spec(ROOT / "specs" / "agent_a1.yaml")))
    cell = ConveyorCell(config, load_scenario(scenario), seed=seed)
    hold = np.zeros(6)
    ticks = int(seconds * 1000)
    start = time.perf_counter()
    for tick in range(ticks):
        if tick % 40 == 0:
            cell.read_camera()
        cell.read_effector()
        cell.apply_effector(hold, 0.08)
        cell.step()
    wall = time.perf_counter() - start
    cell.close()
    return seconds / wall


def end_to_end(seconds: float, scenario: Path, seed: int) -> tuple[float, dict]:
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import load_spec

    system = load_spec(ROOT / "specs" / "agent_a1.yaml")
    result = run_system(system, RunOptions(seed=seed, duration_s=seconds, scenario=scenario))
    return result.report["real_time_factor"], result.report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument(
        "--scenario", type=Path, default=ROOT / "specs" / "scenarios" / "default.yaml"
    )
    args = parser.parse_args()
    alone, e2e, ratios, reports = [], [], [], []
    for _ in range(args.rounds):
        a = plant_alone(args.seconds, args.scenario, args.seed)
        b, report = end_to_end(args.seconds, args.scenario, args.seed)
        alone.append(a)
        e2e.append(b)
        ratios.append(b / a)
        reports.append(report)
    print(f"{args.seconds:g} s simulated, seed {args.seed}, {args.rounds} alternating rounds")
    print(
        f"plant alone  real-time factor: median {statistics.median(alone):.3f} "
        f"(min {min(alone):.3f}, max {max(alone):.3f})"
    )
    print(
        f"end to end   real-time factor: median {statistics.median(e2e):.3f} "
        f"(min {min(e2e):.3f}, max {max(e2e):.3f})"
    )
    print(
        f"ratio end-to-end / plant alone: median {statistics.median(ratios):.3f} "
        f"(min {min(ratios):.3f}, max {max(ratios):.3f}); goal >= 0.80"
    )
    for name, budget in BUDGET_P99_MS.items():
        p50 = statistics.median(r["subsystems"][name]["compute_ms"]["p50"] for r in reports)
        p99 = statistics.median(r["subsystems"][name]["compute_ms"]["p99"] for r in reports)
        worst = max(r["subsystems"][name]["compute_ms"]["max"] for r in reports)
        overruns = sum(r["subsystems"][name]["overruns"] for r in reports)
        print(
            f"{name:5s} step compute: p50 {p50:.3f} ms, p99 {p99:.3f} ms (budget {budget} ms), "
            f"max {worst:.3f} ms, overruns {overruns}"
        )


if __name__ == "__main__":
    main()
