"""The speed-up of `redcube sweep`: the same campaign with 1 worker and with N, side by side.

Runs one campaign (by default the reference agent on the short scenario, 8 seeds, 10
simulated seconds each) once per worker count, each into a fresh folder, exactly as
`redcube sweep SPEC --scenario F --seeds 1-8 --duration 10 --jobs N --out DIR` does (plots
left out: they are the same work whatever N), and prints per worker count: the campaign's
wall time, the sum of the jobs' own times, the CPU time of its workers, the speed-up over 1
worker and the efficiency (speed-up / workers); then what starting a worker costs: the
time from spawning the process to its being ready for a job (Python, redcube, the
interpreter), and what a job spends around its run (building the variant, starting the
plant) on its worker's first job and on later ones. The CPU time hardly depends on what
else the machine is doing, so the difference between the rows is the cost of the extra
workers even on a busy machine, where the wall times cannot show a speed-up.

Run: python benchmarks/sweep.py [--spec F] [--scenario F] [--seeds 1-8] [--duration 10]
     [--jobs 1,2]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

from redcube.campaign.backends import LocalBackend
from redcube.campaign.plan import CampaignRequest, make_plan
from redcube.campaign.store import prepare
from redcube.campaign.summary import summarise
from redcube.campaign.sweep import run_sweep

ROOT = Path(__file__).resolve().parent.parent


def campaign(request: CampaignRequest, workers: int, folder: Path) -> dict:
    plan = make_plan(request)
    store = prepare(folder)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = run_sweep(plan, store, LocalBackend(workers=workers, log_dir=store.logs))
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    summary = summarise(store)
    assert summary is not None
    reports = summary.reports
    jobs = [r["job"] for r in reports]
    by_pid: dict[int, list[dict]] = {}
    for job in sorted(jobs, key=lambda j: j["key"]):
        by_pid.setdefault(job["pid"], []).append(job)
    first = [js[0] for js in by_pid.values()]
    later = [j for js in by_pid.values() for j in js[1:]]
    around = {id(r["job"]): r["job"]["elapsed_s"] - r["wall_time_s"] for r in reports}
    return {
        "workers": workers,
        "wall_s": wall,
        "cpu_s": cpu,
        "jobs": len(reports),
        "failed": result.failed,
        "job_s": sum(j["elapsed_s"] for j in jobs),
        "startups": result.startups,
        "first_around_s": [around[id(j)] for j in first],
        "later_around_s": [around[id(j)] for j in later],
        "outcomes": sorted(
            (r["job"]["key"], r["outcome"], str((r.get("plant") or {}).get("targets_binned")))
            for r in reports
        ),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", default=str(ROOT / "specs" / "agent_a1.yaml"))
    parser.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "short.yaml"))
    parser.add_argument("--seeds", default="1-8")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--jobs", default=f"1,{os.cpu_count() or 1}")
    args = parser.parse_args()
    request = CampaignRequest(
        spec=Path(args.spec),
        scenarios=(Path(args.scenario),),
        seeds=args.seeds,
        duration_s=args.duration,
    )
    counts = [int(n) for n in args.jobs.split(",")]
    results = []
    with tempfile.TemporaryDirectory(prefix="redcube-sweep-bench-") as tmp:
        for n in counts:
            results.append(campaign(request, n, Path(tmp) / f"jobs-{n}"))
    base = results[0]
    print(
        f"campaign: {Path(args.spec).name} on {Path(args.scenario).name}, seeds {args.seeds}, "
        f"{args.duration:g} s simulated per job; {os.cpu_count()} cores"
    )
    print(
        f"{'workers':>7} {'wall s':>8} {'sum of jobs s':>13} {'workers cpu s':>13} "
        f"{'speed-up':>8} {'efficiency':>10}"
    )
    for r in results:
        speedup = base["wall_s"] * base["workers"] / r["wall_s"]
        print(
            f"{r['workers']:>7} {r['wall_s']:>8.1f} {r['job_s']:>13.1f} {r['cpu_s']:>13.1f} "
            f"{speedup:>8.2f} "
            f"{speedup / r['workers']:>10.2f}"
        )
    if len(results) > 1:
        print(
            f"wall-time ratio, {counts[0]} worker(s) / {counts[-1]}: "
            f"{results[0]['wall_s'] / results[-1]['wall_s']:.2f}"
        )
    startups = [s for r in results for s in r["startups"]]
    first = [s for r in results for s in r["first_around_s"]]
    later = [s for r in results for s in r["later_around_s"]]
    print(
        f"worker start-up (spawn to ready): median {statistics.median(startups):.2f} s "
        f"over {len(startups)} workers (min {min(startups):.2f}, max {max(startups):.2f})"
    )
    if first:
        median = statistics.median(first)
        print(f"around a worker's first run (build, plant start): median {median:.2f} s")
    if later:
        print(f"around a later run on the same worker: median {statistics.median(later):.2f} s")
    same = all(r["outcomes"] == base["outcomes"] for r in results)
    print("same outcomes for every worker count:", "yes" if same else "NO")
    return 0 if same and not any(r["failed"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
