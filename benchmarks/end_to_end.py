# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The reference agent's speed against the plant alone, side by side in one run.

Plant alone: `benchmarks/plant.py`'s own real-time factor — the cell stepped at 1 kHz with
a camera frame every 40 ms, the arm holding its home pose (what the plant must do whatever
the agent). End to end:
`specs/agent_a1.yaml` run by the interpreter against the same cell, scenario and seed for
the same simulated time. The two alternate, round after round, so drift in the machine's
speed hits both; the figure to judge is the ratio of their real-time factors, in CPU time
of the process (which other programs do not inflate) and in wall time. Also printed:
each subsystem's p50 / p99 / max step compute (the receptor's excludes the rendering, which
is the plant's) against the budgets: e1_1 p99 <= 0.2 ms, c1 p99 <= 1 ms, r1_1 p99 <= 8 ms.

Run: python benchmarks/end_to_end.py [--seconds 20] [--rounds 3] [--scenario FILE]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BUDGET_P99_MS = {"e1_1": 0.2, "c1": 1.0, "r1_1": 8.0}


def plant_alone(seconds: float) -> tuple[float, float]:
    """benchmarks/plant.py's own figure: (CPU, wall) real-time factor of the cell alone."""
    spec = importlib.util.spec_from_file_location("plant_benchmark", ROOT / "benchmarks" / "plant.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    cpu, wall, _ = module.real_time_factor(seconds, 640, 480)
    return cpu, wall


def end_to_end(seconds: float, scenario: Path, seed: int) -> tuple[float, float, dict]:
    """(CPU, wall) real-time factor of the agent run against the cell, and its report."""
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import load_spec

    system = load_spec(ROOT / "specs" / "agent_a1.yaml")
    c0, w0 = time.process_time(), time.perf_counter()
    result = run_system(system, RunOptions(seed=seed, duration_s=seconds, scenario=scenario))
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return seconds / cpu, seconds / wall, result.report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0, help="0: the cubes of plant.py's default scenario")
    parser.add_argument(
        "--scenario", type=Path, default=ROOT / "specs" / "scenarios" / "default.yaml"
    )
    args = parser.parse_args()
    rows: dict[str, list[float]] = {}
    reports = []
    for _ in range(args.rounds):
        a_cpu, a_wall = plant_alone(args.seconds)
        b_cpu, b_wall, report = end_to_end(args.seconds, args.scenario, args.seed)
        for key, value in (("alone_cpu", a_cpu), ("alone_wall", a_wall), ("e2e_cpu", b_cpu),
                           ("e2e_wall", b_wall), ("ratio_cpu", b_cpu / a_cpu),
                           ("ratio_wall", b_wall / a_wall)):
            rows.setdefault(key, []).append(value)
        reports.append(report)

    def show(key: str) -> str:
        v = rows[key]
        return f"median {statistics.median(v):.3f} (min {min(v):.3f}, max {max(v):.3f})"

    print(f"{args.seconds:g} s simulated, seed {args.seed}, {args.rounds} alternating rounds")
    print(f"plant alone (benchmarks/plant.py) real-time factor: CPU {show('alone_cpu')}; wall {show('alone_wall')}")
    print(f"end to end                        real-time factor: CPU {show('e2e_cpu')}; wall {show('e2e_wall')}")
    print(f"ratio end-to-end / plant alone: CPU {show('ratio_cpu')}; wall {show('ratio_wall')}; goal >= 0.80")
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
