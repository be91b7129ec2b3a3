# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The reference agent's pick cycle at the belt's top speed: the time from one grasp to the next.

One run of `specs/agent_a1.yaml` against a scenario of red cubes only, spaced so closely
(`--spacing`, default 0.12 m) at a constant 0.10 m/s that a cube is always waiting, for
`--duration` seconds of spawning (default 40). Prints every interval between consecutive
grasps, their median, minimum and maximum, and the belt length one arm can keep up with
(median cycle × speed): a scenario with red cubes closer than that outruns one arm.

Run: python benchmarks/pick_cycle.py [--seed 1] [--spacing 0.12] [--duration 40]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPEED = 0.10

SCENARIO = """seed: {seed}
duration_s: {duration}
belt:
  speed_mps: {{profile: constant, value: {speed}}}
cubes:
  spacing_m: [{spacing}, {spacing}]
  size_m: [0.03, 0.06]
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05]
  colors:
    - {{name: red, rgb: [0.85, 0.10, 0.10], target: true, weight: 1}}
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--spacing", type=float, default=0.12)
    parser.add_argument("--duration", type=float, default=40.0)
    args = parser.parse_args()
    from redcube.runtime.session import RunOptions, run_system
    from redcube.spec.load import load_spec

    with tempfile.TemporaryDirectory() as tmp:
        scenario = Path(tmp) / "saturated.yaml"
        scenario.write_text(
            SCENARIO.format(
                seed=args.seed, duration=args.duration, speed=SPEED, spacing=args.spacing
            )
        )
        system = load_spec(ROOT / "specs" / "agent_a1.yaml")
        report = run_system(system, RunOptions(scenario=scenario)).report
    plant = report["plant"]
    grasps = sorted(c["t_grasp_s"] for c in plant["cubes"] if c["t_grasp_s"] is not None)
    cycles = [b - a for a, b in zip(grasps, grasps[1:], strict=False)]
    print(
        f"red cubes every {args.spacing} m at {SPEED} m/s, seed {args.seed}: "
        f"{plant['targets_binned']} of {plant['targets_spawned']} binned, {len(grasps)} grasps"
    )
    if not cycles:
        print("fewer than two grasps: no cycle to measure")
        return
    print("grasp to grasp (s):", ", ".join(f"{c:.2f}" for c in cycles))
    median = statistics.median(cycles)
    print(
        f"pick cycle: median {median:.2f} s (min {min(cycles):.2f}, max {max(cycles):.2f}, "
        f"{len(cycles)} cycles); one arm keeps up with a red cube every {median * SPEED:.2f} m of belt"
    )


if __name__ == "__main__":
    main()
