"""Plant benchmark: physics step, camera frame, and the plant's real-time factor.

Run from the repository root: `python benchmarks/plant.py`. Every figure is measured in
CPU time of this process (`time.process_time`), which other programs on the machine do not
inflate; the real-time factor is also given in wall time. It prints:
- physics step time (ms), with the default scenario's cubes on the belt and the arm
  holding its home pose;
- camera frame time (ms) at 320x240 and 640x480, with a cube in view;
- real-time factor of the plant alone over 10 simulated seconds: physics at 1 kHz, the
  camera read at 25 Hz (every 40th step), no agent, the arm holding home.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from redcube.plant import CellConfig, ConveyorCell, Scenario


def _cell(width: int = 640, height: int = 480) -> ConveyorCell:
    config = CellConfig.model_validate({"camera": {"width": width, "height": height}})
    return ConveyorCell(config, Scenario())


def physics_step_ms(steps: int) -> tuple[float, float]:
    """Median and 95th percentile of a step's CPU time (in blocks of 100), after warm-up."""
    cell = _cell()
    for _ in range(5000):
        cell.step()
    times = []
    for _ in range(steps // 100):
        t0 = time.process_time()
        for _ in range(100):
            cell.step()
        times.append((time.process_time() - t0) / 100)
    cell.close()
    return statistics.median(times) * 1e3, float(np.percentile(times, 95)) * 1e3


def camera_ms(width: int, height: int, frames: int) -> float:
    """Median CPU time of one camera frame with a cube in view."""
    cell = _cell(width, height)
    for _ in range(4000):  # the first cube reaches the middle of the view
        cell.step()
    cell.read_camera()
    times = []
    for _ in range(frames):
        t0 = time.process_time()
        cell.read_camera()
        times.append(time.process_time() - t0)
    cell.close()
    return statistics.median(times) * 1e3


def real_time_factor(seconds: float, width: int, height: int) -> tuple[float, float, float]:
    """Simulated seconds per CPU second and per wall second; rendering's share of CPU."""
    cell = _cell(width, height)
    render = 0.0
    c0, w0 = time.process_time(), time.perf_counter()
    for tick in range(round(seconds * 1000)):
        cell.step()
        if tick % 40 == 0:
            r0 = time.process_time()
            cell.read_camera()
            render += time.process_time() - r0
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    cell.close()
    return seconds / cpu, seconds / wall, render / cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time for the RTF")
    args = parser.parse_args()
    cpu = platform.processor() or platform.machine()
    print(f"machine: {cpu}, {os.cpu_count()} cores, python {platform.python_version()}")
    median, p95 = physics_step_ms(10000)
    print(f"physics step: median {median:.3f} ms, p95 {p95:.3f} ms")
    for width, height in ((320, 240), (640, 480)):
        print(f"camera frame {width}x{height}: median {camera_ms(width, height, 50):.1f} ms")
    for width, height in ((320, 240), (640, 480)):
        rtf, rtf_wall, share = real_time_factor(args.seconds, width, height)
        print(
            f"real-time factor, physics 1 kHz + camera 25 Hz at {width}x{height}, "
            f"{args.seconds:g} s simulated: {rtf:.2f} (wall: {rtf_wall:.2f}; "
            f"rendering {share:.0%} of CPU time)"
        )


if __name__ == "__main__":
    main()
