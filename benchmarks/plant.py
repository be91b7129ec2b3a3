# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""Plant benchmark: what a simulated second of the conveyor cell costs, part by part.

Run from the repository root: `python benchmarks/plant.py [--seconds 10] [--rounds 3]`.
Figures are CPU time of this process (`time.process_time`), which other programs on the
machine do not inflate; real-time factors are also given in wall time. Each figure is
measured once per round, the contenders of a comparison alternating within a round, and
printed as median (min–max) over the rounds. It prints:
- the physics step (`p.stepSimulation`) with the default scenario's cubes on the belt and
  the arm holding home, and what of it the cubes, the arm and the belt each cost (the step
  timed again after removing them in turn), for the box carrier and the slat ring;
- a camera frame, composited and rendered whole, at 320x240 and 640x480: with a cube in
  view, and with the arm over the belt (its wrist 0.2 m under the lens);
- the plant alone — the cell at 1 kHz, the camera read at 25 Hz, the arm holding home, no
  agent — with the composited and the full camera: real-time factor (CPU and wall) and the
  milliseconds of each part per simulated second (ConveyorCell.profile).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable
from functools import partial

import pybullet as p

from redcube.plant import CellConfig, ConveyorCell, Scenario
from redcube.plant.cell import StepProfile

ARM_OVER_BELT = (1.9767, -1.4613, 1.8507, -1.9602, -1.5708, 0.4059)
"""Joint angles putting the TCP at (-0.30, 0.42, 0.16), pointing down, over the belt in the
middle of the camera's view (a picker's pose while it takes a cube)."""
PARTS = ("physics", "camera", "scoring", "arm_read", "arm_command", "belt", "spawning")


def _cell(
    width: int = 640, height: int = 480, render: str = "composited", carrier: str = "box"
) -> ConveyorCell:
    config = CellConfig.model_validate(
        {
            "camera": {"width": width, "height": height, "render": render},
            "belt": {"carrier": carrier},
        }
    )
    return ConveyorCell(config, Scenario())


def _steps_us(client: int, steps: int) -> float:
    t0 = time.process_time()
    for _ in range(steps):
        p.stepSimulation(physicsClientId=client)
    return (time.process_time() - t0) / steps * 1e6


def physics_breakdown(carrier: str, steps: int = 3000) -> dict[str, float]:
    """Microseconds of one physics step, and of each part (removed in turn, re-timed).

    At 12 s into the default scenario (a cube on the belt, the arm at home)."""
    cell = _cell(64, 48, carrier=carrier)
    for _ in range(12000):
        cell.step()
    c = cell.client
    out = {"cubes on the belt": float(len(cell.scorer.live))}
    total = last = _steps_us(c, steps)
    for part, bodies in (
        ("cubes", [item.body for item in cell.scorer.live.values()]),
        ("arm", [cell.arm.body]),
        ("drawn slats" if carrier == "box" else "slats", list(cell.belt.slats)),
        ("carrier box", [cell.belt.box] if carrier == "box" else []),
    ):
        if not bodies and part == "carrier box":
            continue
        for body in bodies:
            p.removeBody(body, physicsClientId=c)
        now = _steps_us(c, steps)
        out[part] = last - now
        last = now
    out["floor and container"] = last
    out["step"] = total
    cell.close()
    return out


def camera_ms(width: int, height: int, render: str, arm_over_belt: bool, frames: int) -> float:
    """Median CPU time of one camera frame with a cube in view (and the arm, if asked)."""
    cell = _cell(width, height, render)
    for _ in range(4000):  # the first cube reaches the middle of the view
        cell.step()
    if arm_over_belt:
        for joint, angle in zip(cell.arm.joints, ARM_OVER_BELT, strict=True):
            p.resetJointState(cell.arm.body, joint, angle, physicsClientId=cell.client)
    cell.camera.frame()
    times = []
    for _ in range(frames):
        cell.step()  # the belt and the cube move between frames
        t0 = time.process_time()
        cell.camera.frame()
        times.append(time.process_time() - t0)
    cell.close()
    return statistics.median(times) * 1e3


def real_time_factor(
    seconds: float, width: int, height: int, render: str = "composited"
) -> tuple[float, float, float]:
    """Simulated seconds per CPU second and per wall second; rendering's share of CPU."""
    cpu, wall, parts = plant_alone(seconds, width, height, render)
    return seconds / cpu, seconds / wall, parts["camera"] / (cpu / seconds * 1e3)


def plant_alone(
    seconds: float, width: int, height: int, render: str = "composited"
) -> tuple[float, float, dict[str, float]]:
    """(CPU s, wall s, ms of each part per simulated second) of the cell alone: steps at
    1 kHz, the camera read every 40th, the effector read every step, the arm at home."""
    cell = _cell(width, height, render)
    cell.profile = StepProfile(clock=time.process_time)
    c0, w0 = time.process_time(), time.perf_counter()
    for tick in range(round(seconds * 1000)):
        cell.step()
        cell.read_effector()
        if tick % 40 == 0:
            cell.read_camera()
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    parts = {k: v / seconds * 1e3 for k, v in cell.profile.seconds.items()}
    cell.close()
    return cpu, wall, parts


def _rounds(rounds: int, contenders: dict[str, Callable[[], object]]) -> dict[str, list]:
    """Each contender once per round, in turn, round after round."""
    out: dict[str, list] = {name: [] for name in contenders}
    for _ in range(rounds):
        for name, run in contenders.items():
            out[name].append(run())
    return out


def _mmm(values: list[float], fmt: str = ".3f") -> str:
    return f"{statistics.median(values):{fmt}} ({min(values):{fmt}}–{max(values):{fmt}})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seconds", type=float, default=10.0, help="simulated time of the plant-alone runs"
    )
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=30, help="camera frames timed per figure")
    args = parser.parse_args()
    cpu = platform.processor() or platform.machine()
    print(
        f"machine: {cpu}, {os.cpu_count()} cores, python {platform.python_version()}; "
        f"median (min–max) of {args.rounds} rounds"
    )

    print("\nphysics step (µs of CPU), default scenario at 12 s, arm at home:")
    phys = _rounds(args.rounds, {c: partial(physics_breakdown, c) for c in ("box", "slats")})
    for carrier, results in phys.items():
        keys = [k for k in results[0] if k != "cubes on the belt"]
        line = ", ".join(f"{k} {_mmm([r[k] for r in results], '.1f')}" for k in keys)
        print(
            f"  {carrier:5s} carrier: {line}  [{results[0]['cubes on the belt']:.0f} cube(s) on the belt]"
        )

    print("\ncamera frame (ms of CPU), a cube in view:")
    for width, height in ((320, 240), (640, 480)):
        for arm in (False, True):
            frames = _rounds(
                args.rounds,
                {
                    r: partial(camera_ms, width, height, r, arm, args.frames)
                    for r in ("composited", "full")
                },
            )
            comp, full = frames["composited"], frames["full"]
            ratio = [a / b for a, b in zip(comp, full, strict=True)]
            where = "arm over the belt" if arm else "arm at home      "
            print(
                f"  {width}x{height}, {where}: composited {_mmm(comp, '.2f')}, full {_mmm(full, '.2f')}, "
                f"ratio {_mmm(ratio)}"
            )

    print(
        f"\nplant alone, {args.seconds:g} s simulated (1 kHz physics, camera 25 Hz, arm at home):"
    )
    for width, height in ((320, 240), (640, 480)):
        runs = _rounds(
            args.rounds,
            {
                r: partial(plant_alone, args.seconds, width, height, r)
                for r in ("composited", "full")
            },
        )
        for render, results in runs.items():
            rtf_cpu = [args.seconds / cpu for cpu, _, _ in results]
            rtf_wall = [args.seconds / wall for _, wall, _ in results]
            print(
                f"  {width}x{height} {render:10s}: real-time factor CPU {_mmm(rtf_cpu, '.2f')}, wall {_mmm(rtf_wall, '.2f')}"
            )
            parts = "; ".join(
                f"{k} {_mmm([r[2].get(k, 0.0) for r in results], '.1f')}" for k in PARTS
            )
            total = [cpu / args.seconds * 1e3 for cpu, _, _ in results]
            print(f"      ms per simulated second: {parts}; all {_mmm(total, '.1f')}")


if __name__ == "__main__":
    main()
