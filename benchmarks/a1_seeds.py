# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The reference agent's score over many seeds: per-seed table, totals, failures.

A thin use of `redcube sweep`: it runs the campaign that
`redcube sweep SPEC --scenario F --seeds 1-10 --jobs N --out DIR` runs (into `--out`, which
is then resumable and can be summarised and plotted with `redcube sweep summary DIR
--plots`, or into a temporary folder), and prints from its reports: per seed — red cubes
spawned / binned / missed / dropped, other cubes binned, the median grasp error, the
real-time factor and the p99 step compute of each subsystem; then the totals against the
bar (>= 98 % of red cubes binned, no other cube binned, median grasp error <= 3 mm), and
every cube that was not handled as it should have been. With a scenario that has faults
(docs/plant.md, "Faults"): per seed the faults injected of each kind and how often c1 began
a Pick, and per kind what became of the cubes it touched (`fault_effects`).

Run: python benchmarks/a1_seeds.py [--spec F] [--scenario F] [--seeds 1-10] [--workers 2]
     [--duration S] [--out DIR] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

from redcube.campaign.backends import LocalBackend
from redcube.campaign.plan import CampaignRequest, make_plan
from redcube.campaign.store import prepare
from redcube.campaign.summary import grasp_errors, summarise
from redcube.campaign.sweep import run_sweep
from redcube.errors import SpecError

ROOT = Path(__file__).resolve().parent.parent


def run_campaign(args: argparse.Namespace, folder: Path) -> list[dict]:
    """The campaign's reports, each with the cell's counts and cubes beside the run's keys."""
    request = CampaignRequest(
        spec=Path(args.spec),
        scenarios=(Path(args.scenario),),
        seeds=args.seeds,
        duration_s=args.duration,
    )
    plan = make_plan(request)
    store = prepare(folder)
    run_sweep(plan, store, LocalBackend(workers=args.workers, log_dir=store.logs))
    summary = summarise(store)
    assert summary is not None
    return [{**r, **(r.get("plant") or {}), "seed": r["seed"]} for r in summary.reports]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("--spec", default=str(ROOT / "specs" / "agent_a1.yaml"))
    parser.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "default.yaml"))
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--duration", type=float, default=None, help="simulated s per run")
    parser.add_argument("--out", type=Path, default=None, help="keep the campaign folder here")
    parser.add_argument("--json", type=Path, default=None, help="write every report here")
    args = parser.parse_args()
    try:
        if args.out is not None:
            reports = run_campaign(args, args.out)
        else:
            with tempfile.TemporaryDirectory(prefix="a1-seeds-") as tmp:
                reports = run_campaign(args, Path(tmp))
    except SpecError as exc:
        for d in exc.diagnostics:
            print(d.render(), file=sys.stderr)
        return 1
    if args.json:
        args.json.write_text(json.dumps(reports, indent=1))
    print(f"scenario {Path(args.scenario).name}, seeds {args.seeds}")
    print(
        f"{'seed':>4} {'red':>4} {'binned':>6} {'missed':>6} {'dropped':>7} {'other binned':>12} "
        f"{'grasp mm':>8} {'RTF':>5} {'p99 c1':>7} {'p99 e1_1':>8} {'p99 r1_1':>8}"
    )
    errors, failures, broken = [], [], []
    for r in reports:
        if r["job"]["status"] != "ok" or "targets_spawned" not in r:
            broken.append(r)
            continue
        errs = grasp_errors(r)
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
    ok = [r for r in reports if r not in broken]
    spawned = sum(r["targets_spawned"] for r in ok)
    binned = sum(r["targets_binned"] for r in ok)
    others = sum(r["non_targets_binned"] for r in ok)
    median = statistics.median(errors) if errors else float("nan")
    share = binned / spawned if spawned else float("nan")
    print(
        f"total: {binned}/{spawned} red cubes binned ({100 * share:.1f} %), other cubes binned: {others}, "
        f"median grasp error {median:.2f} mm"
    )
    met = share >= 0.98 and others == 0 and median <= 3.0 and not broken
    print(
        "bar (>= 98 % binned, 0 others binned, median grasp error <= 3 mm):",
        "met" if met else "NOT met",
    )
    for r in broken:
        print(f"  seed {r['seed']}: the run failed: {r['job']['message']}")
    for seed, c in failures:
        print(
            f"  seed {seed}: cube {c['id']} {c['color']} size {c['size_m'] * 1000:.1f} mm yaw "
            f"{c.get('yaw_deg', 0):.0f} deg lateral {c.get('lateral_m', 0) * 1000:.0f} mm -> {c['outcome']} "
            f"(grasp {c['t_grasp_s']}, release {c['t_release_s']}, error {c['grasp_error_mm']})"
        )
    if any(r.get("faults") for r in ok):
        print_faults(ok)
    return 0


KINDS = ("camera_blackout", "frame_freeze", "gripper_slip", "belt_stop", "belt_jerk", "cube_knock")


def print_faults(reports: list[dict]) -> None:
    """Per seed: red cubes, binned, other cubes binned, each kind's faults injected, how
    often c1 began a Pick; then per kind what became of the cubes the faults touched."""
    print()
    heads = ["blackout", "freeze", "slip", "stop", "jerk", "knock"]
    print(f"{'seed':>4} {'red':>4} {'binned':>6} {'other binned':>12} " + " ".join(f"{h:>8}" for h in heads) + f" {'Picks':>5}")
    for r in reports:
        faults = r.get("faults") or {}
        counts = [faults.get(k, {}).get("injected", 0) for k in KINDS]
        picks = r.get("behaviours", {}).get("c1", {}).get("selected", {}).get("Pick", 0)
        print(
            f"{r['seed']:>4} {r['targets_spawned']:>4} {r['targets_binned']:>6} {r['non_targets_binned']:>12} "
            + " ".join(f"{n:>8}" for n in counts)
            + f" {picks:>5}"
        )
    for kind, line in fault_effects(reports).items():
        print(f"  {kind}: {line}")


def fault_effects(reports: list[dict]) -> dict[str, str]:
    """What became of the cubes each kind of fault touched, over all the reports: a slip's and
    a knock's cube; for the faults that last, the red cubes being picked meanwhile (seen,
    not yet grasped: from 2 s after spawning to the grasp) and those carried meanwhile."""
    out = {}
    for kind in KINDS:
        events = [(r, e) for r in reports for e in (r.get("faults") or {}).get(kind, {}).get("events", [])]
        if not events:
            out[kind] = "none injected"
            continue
        outcomes: dict[str, int] = {}
        touched = 0
        for r, e in events:
            cubes = {c["id"]: c for c in r["cubes"]}
            if kind in ("gripper_slip", "cube_knock"):
                hit = [cubes[e["cube"]]]
            else:
                start, end = e["t_s"], e["t_s"] + e["duration_s"]
                hit = [
                    c for c in cubes.values()
                    if c["target"] and c["t_spawn_s"] + 2.0 < end
                    and (c["t_grasp_s"] is None or c["t_grasp_s"] > start)
                    and (c.get("end_s") is None or c["end_s"] > start)
                ]
            touched += len(hit)
            for c in hit:
                key = f"{'red' if c['target'] else 'other'} {c['outcome']}"
                outcomes[key] = outcomes.get(key, 0) + 1
        what = ", ".join(f"{n} {k}" for k, n in sorted(outcomes.items())) or "no cube"
        scope = "its cube" if kind in ("gripper_slip", "cube_knock") else "red cubes being picked meanwhile"
        out[kind] = f"{len(events)} injected; {scope}: {what}"
    return out


if __name__ == "__main__":
    sys.exit(main())
