# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""Two arms and their cameras against one: the real-time factor of both, side by side.

One run of this script, in rounds, each round running in turn:
- one arm: `redcube run specs/agent_a1.yaml --scenario specs/scenarios/dense.yaml`;
- two arms: `redcube run specs/two_arms.yaml` (the same scenario: two arms, two cameras, a
  belt 2.35 m long instead of 1.10 m).
Both for the same simulated time (`--seconds`, default 30). The contenders alternate, so
drift in the machine's speed hits both; each figure is the median (min–max) over the
rounds: real-time factor in CPU time of the process (which other programs do not inflate)
and in wall time, and the ratio of the two-arm run's cost to the one-arm run's. Then, from
one more profiled run of each, what a simulated second costs part by part: the cell's
phases and device reads (each camera and each arm apart), each subsystem's steps, and the
rest; and each run's red cubes binned and picks per minute.

Run: python benchmarks/two_arms.py [--rounds 3] [--seconds 30] [--seed 1]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

from profiling import profiled

ROOT = Path(__file__).resolve().parent.parent
ONE = ROOT / "specs" / "agent_a1.yaml"
TWO = ROOT / "specs" / "two_arms.yaml"
DENSE = ROOT / "specs" / "scenarios" / "dense.yaml"


def run(spec: Path, seconds: float, seed: int, progress: Any = None) -> dict:
    """One run against the dense scenario: CPU and wall seconds, its report."""
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import load_spec

    system = load_spec(spec)
    options = RunOptions(duration_s=seconds, seed=seed, scenario=DENSE)
    c0, w0 = time.process_time(), time.perf_counter()
    result = run_system(system, options, progress=progress)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return {"cpu": cpu, "wall": wall, "report": result.report, "sim": result.report["sim_time_s"]}


def breakdown(spec: Path, seconds: float, seed: int) -> tuple[float, dict[str, float], dict]:
    """Milliseconds per simulated second of each part of a run, and its report."""
    sim, parts, result = profiled(lambda progress: run(spec, seconds, seed, progress=progress))
    return sim, parts, result["report"]


def _mmm(values: list[float], fmt: str = ".2f") -> str:
    return f"{statistics.median(values):{fmt}} ({min(values):{fmt}}–{max(values):{fmt}})"


def picks(report: dict) -> str:
    """Red cubes binned of those spawned, by arm, and picks per minute of simulated time."""
    plant = report["plant"]
    arms = plant.get("arms", {})
    by_arm = ", ".join(f"{n} {a['targets_binned']}" for n, a in arms.items())
    per_min = plant["targets_binned"] / report["sim_time_s"] * 60
    return (
        f"red binned {plant['targets_binned']}/{plant['targets_spawned']} ({by_arm}), "
        f"{per_min:.1f} picks/min, other cubes binned {plant['non_targets_binned']}, "
        f"taken by two arms {plant.get('taken_by_two_arms', 0)}, "
        f"arm collisions {plant.get('arm_collisions', {}).get('count', 0)}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated s per run")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rows: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        one = run(ONE, args.seconds, args.seed)
        two = run(TWO, args.seconds, args.seed)
        for name, r in (("one arm", one), ("two arms", two)):
            rows.setdefault(f"{name} CPU", []).append(r["sim"] / r["cpu"])
            rows.setdefault(f"{name} wall", []).append(r["sim"] / r["wall"])
        rows.setdefault("two / one CPU", []).append(two["cpu"] / one["cpu"])
        rows.setdefault("two / one wall", []).append(two["wall"] / one["wall"])
    print(
        f"dense scenario, seed {args.seed}, {args.seconds:g} s simulated, {args.rounds} "
        "alternating rounds; median (min–max)"
    )
    print(f"{'':36s} {'CPU':>24s} {'wall':>24s}")
    for name in ("one arm", "two arms"):
        print(
            f"{name + ': real-time factor':36s} {_mmm(rows[name + ' CPU']):>24s} {_mmm(rows[name + ' wall']):>24s}"
        )
    print(
        f"{'two arms cost / one arm cost':36s} {_mmm(rows['two / one CPU']):>24s} {_mmm(rows['two / one wall']):>24s}"
    )
    profiles = {}
    for name, spec in (("one arm", ONE), ("two arms", TWO)):
        profiles[name] = breakdown(spec, args.seconds, args.seed)
    keys = sorted({k for _, parts, _ in profiles.values() for k in parts})
    keys.sort(key=lambda k: -profiles["two arms"][1].get(k, 0.0))
    print("\nwhat a simulated second costs (ms, wall clock; one profiled run each):")
    print(f"  {'':44s} {'one arm':>9s} {'two arms':>9s}")
    for key in keys:
        a, b = (profiles[n][1].get(key) for n in ("one arm", "two arms"))
        shown = [f"{v:9.1f}" if v is not None else f"{'':9s}" for v in (a, b)]
        print(f"  {key:44s} {shown[0]} {shown[1]}")
    totals = [sum(profiles[n][1].values()) for n in ("one arm", "two arms")]
    print(f"  {'all':44s} {totals[0]:9.1f} {totals[1]:9.1f}")
    for name, (_, _, report) in profiles.items():
        print(f"{name}: {picks(report)}")


if __name__ == "__main__":
    main()
