# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The reference agent's speed, composited camera against full render, and the plant alone.

One run of this script, in rounds, each round running in turn:
- plant alone: `benchmarks/plant.py`'s figure — the cell stepped at 1 kHz with a camera
  frame every 40 ms and the effector read every step, the arm holding its home pose (what
  the plant must do whatever the agent), for the simulated time of the default run;
- end to end, composited camera: `redcube run specs/agent_a1.yaml` (the default scenario
  and seed, until the cell is finished), as the interpreter runs it;
- end to end, full render: the same with `plant.params: {camera: {render: full}}`;
- with `--video`, end to end composited with `--video` (an MP4 in a temporary folder).
The contenders alternate, round after round, so drift in the machine's speed hits all of
them; each figure is printed as median (min–max) over the rounds: real-time factor in CPU
time of the process (which other programs do not inflate) and in wall time, and the ratio
of the composited run to the plant alone and to the full render. Then: whether the
composited and full runs' reports agree (outcomes, grasp times and errors, behaviours,
final memory), each subsystem's p50 / p99 / max step compute against its budget, and what a
simulated second of the composited run costs, part by part (one more run, profiled: the
cell's phases and device reads, each subsystem's steps, and the rest).

Run: python benchmarks/end_to_end.py [--rounds 3] [--seconds S] [--video] [--no-full]
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from profiling import profiled

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "agent_a1.yaml"
BUDGET_P99_MS = {"e1_1": 0.2, "c1": 1.0, "r1_1": 8.0}
GOALS = {
    "e2e composited CPU": 3.0,
    "composited / plant alone": 0.90,
    "e2e composited + video wall": 1.5,
}


def _plant_benchmark() -> Any:
    spec = importlib.util.spec_from_file_location(
        "plant_benchmark", ROOT / "benchmarks" / "plant.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _system(render: str) -> Any:
    from redcube.spec.load import load_spec

    system = load_spec(SPEC)
    params = {
        **dict(system.plant.params),
        "camera": {**dict(system.plant.params.get("camera", {})), "render": render},
    }
    return dataclasses.replace(system, plant=dataclasses.replace(system.plant, params=params))


def end_to_end(
    render: str, seconds: float | None, video: bool = False, progress: Any = None
) -> dict:
    """One run of the reference agent against the cell: CPU and wall seconds, its report."""
    from redcube.runtime.session import RunOptions, run_system

    system = _system(render)
    with tempfile.TemporaryDirectory() as tmp:
        options = RunOptions(duration_s=seconds, video=Path(tmp) / "run.mp4" if video else None)
        c0, w0 = time.process_time(), time.perf_counter()
        result = run_system(system, options, progress=progress)
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return {"cpu": cpu, "wall": wall, "report": result.report, "sim": result.report["sim_time_s"]}


def _mmm(values: list[float], fmt: str = ".2f") -> str:
    return f"{statistics.median(values):{fmt}} ({min(values):{fmt}}–{max(values):{fmt}})"


def _differences(a: dict, b: dict) -> list[str]:
    """Where two runs' reports differ in what the agent did (not in timing)."""
    out = []
    for key in ("outcome", "sim_time_s", "behaviours", "final_memory"):
        if a.get(key) != b.get(key):
            out.append(key)
    cubes_a, cubes_b = a["plant"]["cubes"], b["plant"]["cubes"]
    if len(cubes_a) != len(cubes_b):
        out.append("number of cubes")
    for ca, cb in zip(cubes_a, cubes_b, strict=False):
        for key in ("outcome", "t_grasp_s", "t_release_s", "grasp_error_mm"):
            if ca.get(key) != cb.get(key):
                out.append(f"cube {ca['id']} {key}: {ca.get(key)} / {cb.get(key)}")
    return out


SLOW_FRAME_S = 0.030
"""A composited frame slower than this is counted apart: the frames of each grasp, with the
arm close to the lens (docs/plant.md, "On a slower machine")."""


def breakdown(seconds: float | None) -> tuple[float, dict[str, float], list[float]]:
    """Milliseconds per simulated second of each part of a composited run, and the wall
    time of each of its composited camera frames (s)."""
    from redcube.plant.compositing import Compositor

    frame = Compositor.frame
    times: list[float] = []

    def timed(self: Compositor) -> Any:
        t0 = time.perf_counter()
        try:
            return frame(self)
        finally:
            times.append(time.perf_counter() - t0)

    Compositor.frame = timed  # type: ignore[method-assign]
    try:
        sim, parts, _ = profiled(
            lambda progress: end_to_end("composited", seconds, progress=progress)
        )
    finally:
        Compositor.frame = frame  # type: ignore[method-assign]
    return sim, parts, times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument(
        "--seconds",
        type=float,
        default=None,
        help="cap on simulated time (default: the whole default run)",
    )
    parser.add_argument(
        "--video", action="store_true", help="also time the composited run with --video"
    )
    parser.add_argument(
        "--no-full", action="store_true", help="leave out the full render (it is slow)"
    )
    args = parser.parse_args()
    plant = _plant_benchmark()
    rows: dict[str, list[float]] = {}
    reports: dict[str, list[dict]] = {"composited": [], "full": []}
    sim_s = None

    def add(key: str, value: float) -> None:
        rows.setdefault(key, []).append(value)

    for _ in range(args.rounds):
        comp = end_to_end("composited", args.seconds)
        sim_s = comp["sim"]
        cpu, wall, _ = plant.plant_alone(sim_s, 640, 480, "composited")
        add("plant alone CPU", sim_s / cpu)
        add("plant alone wall", sim_s / wall)
        add("e2e composited CPU", sim_s / comp["cpu"])
        add("e2e composited wall", sim_s / comp["wall"])
        reports["composited"].append(comp["report"])
        add("composited / plant alone", cpu / comp["cpu"])
        add("composited / plant alone (wall)", wall / comp["wall"])
        if not args.no_full:
            full = end_to_end("full", args.seconds)
            add("e2e full CPU", sim_s / full["cpu"])
            add("e2e full wall", sim_s / full["wall"])
            add("composited / full", full["cpu"] / comp["cpu"])
            add("composited / full (wall)", full["wall"] / comp["wall"])
            reports["full"].append(full["report"])
        if args.video:
            vid = end_to_end("composited", args.seconds, video=True)
            add("e2e composited + video CPU", sim_s / vid["cpu"])
            add("e2e composited + video wall", sim_s / vid["wall"])

    print(f"default run: {sim_s:g} s simulated, {args.rounds} alternating rounds; median (min–max)")
    print(f"{'':34s} {'real-time factor, CPU':>26s} {'wall':>26s}")
    for name, cpu_key, wall_key in (
        ("plant alone (benchmarks/plant.py)", "plant alone CPU", "plant alone wall"),
        ("end to end, composited camera", "e2e composited CPU", "e2e composited wall"),
        ("end to end, full render", "e2e full CPU", "e2e full wall"),
        (
            "end to end, composited, --video",
            "e2e composited + video CPU",
            "e2e composited + video wall",
        ),
        ("composited / plant alone", "composited / plant alone", "composited / plant alone (wall)"),
        ("composited / full render (speed-up)", "composited / full", "composited / full (wall)"),
    ):
        if cpu_key in rows:
            print(f"{name:34s} {_mmm(rows[cpu_key]):>26s} {_mmm(rows[wall_key]):>26s}")
    for key, goal in GOALS.items():
        if key in rows:
            median = statistics.median(rows[key])
            print(
                f"goal {key} >= {goal}: median {median:.2f} ({'met' if median >= goal else 'NOT met'})"
            )

    if reports["full"]:
        diffs = [
            _differences(a, b) for a, b in zip(reports["composited"], reports["full"], strict=True)
        ]
        same = all(not d for d in diffs)
        print(
            "composited and full runs:",
            "the same outcomes, grasp times and errors, behaviours and final memory"
            if same
            else f"differ: {diffs[0][:6]}",
        )
    for name, budget in BUDGET_P99_MS.items():
        subs = [r["subsystems"][name] for r in reports["composited"]]
        p50 = statistics.median(s["compute_ms"]["p50"] for s in subs)
        p99 = statistics.median(s["compute_ms"]["p99"] for s in subs)
        worst = max(s["compute_ms"]["max"] for s in subs)
        overruns = sum(s["overruns"] for s in subs)
        print(
            f"{name:5s} step compute (composited runs): p50 {p50:.3f} ms, p99 {p99:.3f} ms (budget {budget} ms), max {worst:.3f} ms, overruns {overruns}"
        )
    camera = reports["composited"][0]["plant"].get("camera")
    if camera:
        print(
            f"camera: {camera['render']}, {camera['frames']} frames, {camera['full_frames']} rendered whole"
        )

    sim, parts, frames = breakdown(args.seconds)
    print(
        f"\nwhat a simulated second of the composited run costs (ms, wall clock; one profiled run, {sim:.1f} s):"
    )
    for key, value in sorted(parts.items(), key=lambda kv: -kv[1]):
        print(f"  {key:44s} {value:7.1f}")
    print(f"  {'all':44s} {sum(parts.values()):7.1f}")
    slow = [t for t in frames if t > SLOW_FRAME_S]
    if frames:
        print(
            f"camera frames: {len(frames)}, median {statistics.median(frames) * 1e3:.2f} ms; "
            f"{len(slow)} over {SLOW_FRAME_S * 1e3:.0f} ms (the arm close to the lens) cost "
            f"{sum(slow) / sim * 1e3:.1f} ms a simulated second of the camera's "
            f"{sum(frames) / sim * 1e3:.1f}"
        )


if __name__ == "__main__":
    main()
