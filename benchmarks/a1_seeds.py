# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The reference agent's score over many seeds: per-seed table, totals, failures.

Runs `specs/agent_a1.yaml` on a scenario for each seed (in parallel worker processes, one
per core by default), as `redcube run --seed N --report ...` would, and prints:
per seed — red cubes spawned / binned / missed / dropped, other cubes binned, the median
grasp error, the real-time factor and the p99 step compute of each subsystem; then the
totals against the bar (≥ 98 % of red cubes binned, no other cube binned, median grasp
error ≤ 3 mm), and every cube that was not handled as it should have been.

Run: python benchmarks/a1_seeds.py [--scenario FILE] [--seeds 1-10] [--workers 2] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_one(args: tuple[str, str, int]) -> dict:
    spec, scenario, seed = args
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import load_spec

    system = load_spec(spec)
    result = run_system(system, RunOptions(seed=seed, scenario=Path(scenario)))
    report = result.report
    # The cell's counts and cubes (the report's plant section) beside the run's own keys.
    return {**report, **report.get("plant", {}), "seed": seed}


def seeds_of(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", default=str(ROOT / "specs" / "agent_a1.yaml"))
    parser.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "default.yaml"))
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None, help="write every report here")
    args = parser.parse_args()
    seeds = seeds_of(args.seeds)
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        reports = list(pool.map(run_one, [(args.spec, args.scenario, s) for s in seeds]))
    if args.json:
        args.json.write_text(json.dumps(reports, indent=1))
    print(f"scenario {Path(args.scenario).name}, seeds {args.seeds}")
    print(
        f"{'seed':>4} {'red':>4} {'binned':>6} {'missed':>6} {'dropped':>7} {'other binned':>12} "
        f"{'grasp mm':>8} {'RTF':>5} {'p99 c1':>7} {'p99 e1_1':>8} {'p99 r1_1':>8}"
    )
    errors, failures = [], []
    for r in reports:
        errs = [
            c["grasp_error_mm"]
            for c in r["cubes"]
            if c["target"] and c["grasp_error_mm"] is not None
        ]
        errors += errs
        t = r["subsystems"]
        print(
            f"{r['seed']:>4} {r['targets_spawned']:>4} {r['targets_binned']:>6} {r['targets_missed']:>6} "
            f"{r['targets_dropped']:>7} {r['non_targets_binned']:>12} "
            f"{statistics.median(errs) if errs else float('nan'):>8.2f} {r['real_time_factor']:>5.2f} "
            f"{t['c1']['compute_ms']['p99']:>7.3f} {t['e1_1']['compute_ms']['p99']:>8.3f} "
            f"{t['r1_1']['compute_ms']['p99']:>8.3f}"
        )
        for c in r["cubes"]:
            if c["target"] != (c["outcome"] == "binned"):
                failures.append((r["seed"], c))
    spawned = sum(r["targets_spawned"] for r in reports)
    binned = sum(r["targets_binned"] for r in reports)
    others = sum(r["non_targets_binned"] for r in reports)
    median = statistics.median(errors) if errors else float("nan")
    share = binned / spawned if spawned else float("nan")
    print(
        f"total: {binned}/{spawned} red cubes binned ({100 * share:.1f} %), other cubes binned: {others}, "
        f"median grasp error {median:.2f} mm"
    )
    ok = share >= 0.98 and others == 0 and median <= 3.0
    print(
        "bar (>= 98 % binned, 0 others binned, median grasp error <= 3 mm):",
        "met" if ok else "NOT met",
    )
    for seed, c in failures:
        print(
            f"  seed {seed}: cube {c['id']} {c['color']} size {c['size_m'] * 1000:.1f} mm yaw "
            f"{c.get('yaw_deg', 0):.0f} deg lateral {c.get('lateral_m', 0) * 1000:.0f} mm -> {c['outcome']} "
            f"(grasp {c['t_grasp_s']}, release {c['t_release_s']}, error {c['grasp_error_mm']})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
