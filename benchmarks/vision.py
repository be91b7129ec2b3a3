"""Cost and accuracy of the receptor's vision block on frames the conveyor cell renders.

Two frame sets, both from the cell's camera (640x480, 45° vertical field of view, 0.45 m
above the belt looking straight down; the block runs with its defaults, which are that
camera and belt):
- `run`: the cell runs a scenario (default: the distractors scenario, belt at a constant
  speed) and the camera is read every 40 ms, as r1,1 would. Each measurement is compared
  with the ground truth of the downstream-most red cube wholly in view.
- `crowded`: still frames with four red cubes and three distractors at random places,
  the most blobs a frame is likely to hold, for the worst-case cost.
Only the block's call is timed (rendering is not). The load average is printed because
other processes on the machine slow the figures down.

Run: python benchmarks/vision.py [--frames N] [--noise STD] [--scenario FILE] [--seed S]
"""

from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as p

from redcube.agents.a1.receptor import measure_red_cube
from redcube.plant import CellConfig, ConveyorCell, Scenario, load_scenario

ROOT = Path(__file__).resolve().parent.parent
SPACING_M = (0.10, 0.18)
WARM_UP_S = 3.0
"""The first cubes reach the camera's view about this long after the start."""
DISTRACTORS = {"orange": (1.0, 0.5, 0.0), "magenta": (0.9, 0.1, 0.8), "pink": (1.0, 0.6, 0.7)}


def scenario_for(path: Path, noise: float, seed: int, speed: float) -> Scenario:
    """The scenario file with a constant belt speed, cubes 0.10–0.18 m apart (so that two or
    three are in view at once), the given camera noise and seed."""
    data = load_scenario(path).model_dump()
    data.update(seed=seed, camera={"noise_std": noise, "dropout": 0.0})
    data["belt"]["speed_mps"] = {"profile": "constant", "value": speed}
    data["cubes"]["spacing_m"] = SPACING_M
    return Scenario.model_validate(data)


def wholly_in_view(cell: ConveyorCell, centre: np.ndarray, rot: np.ndarray, size: float,
                   margin_px: float) -> bool:
    """Whether all eight corners of a cube project inside the image, `margin_px` from its
    edges."""
    eye, R = cell.camera_pose()
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    points = centre + (corners * size / 2) @ rot.T
    uvw = (cell.camera_intrinsics() @ (R.T @ (points - eye).T)).T
    uv = uvw[:, :2] / uvw[:, 2:]
    cam = cell.config.camera
    low, high = margin_px, np.array([cam.width, cam.height]) - 1 - margin_px
    return bool((uv >= low).all() and (uv <= high).all())


def expected_cube(cell: ConveyorCell, margin_px: float) -> tuple[np.ndarray, float, float] | None:
    """Ground truth (centre, yaw, size) of the downstream-most red cube wholly in view."""
    best = None
    for record in cell.cubes:
        pose = cell.cube_pose(record.id) if record.target else None
        if pose is None or not wholly_in_view(cell, pose[0], pose[1], record.size_m, margin_px):
            continue
        if best is None or pose[0][0] > best[0][0]:
            best = (pose[0], math.atan2(pose[1][1, 0], pose[1][0, 0]), record.size_m)
    return best


def timed(image: np.ndarray) -> tuple[dict, tuple[float, float]]:
    """The block's result and its cost: wall-clock and CPU seconds (all threads; CPU time
    does not grow when other processes share the cores, wall time does)."""
    wall, cpu = time.perf_counter(), time.process_time()
    out = measure_red_cube(image)
    return out, (time.perf_counter() - wall, time.process_time() - cpu)


def run_frames(scenario: Scenario, frames: int) -> tuple[list[tuple], list[tuple], dict]:
    """Step the cell, read the camera every 40 ms; times, errors and detection counts.

    A red cube whose corners are all 6 px or more inside the image must be reported
    (`missed` otherwise); one within 6 px of the border may be; a report with no red cube
    wholly inside the image, or 5 mm or more from the one expected, is `false`.
    """
    times, errs = [], []
    counts = {"frames": 0, "must_report": 0, "missed": 0, "false": 0}
    with ConveyorCell(CellConfig(), scenario) as cell:
        X_0C = pin.SE3(cell.camera_pose()[1], cell.camera_pose()[0])
        for _ in range(round(WARM_UP_S * 1000)):
            cell.step()
        while counts["frames"] < frames:
            for _ in range(40):
                cell.step()
            image = cell.read_camera()
            must, may = expected_cube(cell, 6.0), expected_cube(cell, 0.0)
            out, dt = timed(image)
            times.append(dt)
            counts["frames"] += 1
            counts["must_report"] += must is not None
            counts["missed"] += must is not None and not out["found"]
            if out["found"]:
                err = errors(X_0C * out["T_CG"], out["w"], *may) if may else None
                counts["false"] += err is None or err[0] >= 5.0
                if err is not None:
                    errs.append(err)
    return times, errs, counts


def errors(X_0G: pin.SE3, w: float, centre: np.ndarray, yaw: float, size: float) -> tuple:
    """Position (mm), yaw modulo 90° (deg) and width (mm) errors."""
    measured_yaw = math.atan2(X_0G.rotation[1, 0], X_0G.rotation[0, 0])
    yaw_err = (math.degrees(measured_yaw - yaw) + 45.0) % 90.0 - 45.0
    return (float(np.linalg.norm(X_0G.translation - centre)) * 1000, yaw_err, (w - size) * 1000)


def crowded_frames(noise: float, frames: int, seed: int) -> list[tuple[float, float]]:
    """Times on still frames with four red cubes and three distractors each."""
    rng = np.random.default_rng(seed)
    quiet = Scenario.model_validate({"seed": seed, "duration_s": 0.001,
                                     "camera": {"noise_std": noise}})
    times = []
    with ConveyorCell(CellConfig(), quiet) as cell:
        top = cell.config.belt.pose.xyz[2]
        colours = [(0.85, 0.1, 0.1)] * 4 + list(DISTRACTORS.values())
        for _ in range(frames):
            bodies = []
            for i, rgb in enumerate(colours):
                size = float(rng.uniform(0.03, 0.06))
                x = -0.40 + 0.044 * i + float(rng.uniform(0.0, 0.01))
                y = 0.40 + (0.06 if i % 2 else -0.06) + float(rng.uniform(-0.02, 0.02))
                shape = p.createVisualShape(p.GEOM_BOX, halfExtents=[size / 2] * 3,
                                            rgbaColor=[*rgb, 1.0], physicsClientId=cell.client)
                quat = p.getQuaternionFromEuler((0.0, 0.0, float(rng.uniform(0, math.pi / 2))))
                bodies.append(p.createMultiBody(0.0, -1, shape, [x, y, top + size / 2], quat,
                                                physicsClientId=cell.client))
            times.append(timed(cell.read_camera())[1])
            for body in bodies:
                p.removeBody(body, physicsClientId=cell.client)
    return times


def report(name: str, times: list[tuple[float, float]]) -> None:
    ms = np.array(times) * 1000
    for column, kind in ((0, "wall"), (1, "cpu")):
        t = ms[:, column]
        print(f"{name:8s} {kind:4s} {len(t):4d} frames   p50 {np.percentile(t, 50):5.2f} ms   "
              f"p99 {np.percentile(t, 99):5.2f} ms   max {t.max():5.2f} ms")


def report_errors(errs: list[tuple]) -> None:
    if not errs:
        print("no measured red cube to compare")
        return
    arr = np.abs(np.array(errs))
    for i, name in enumerate(("position mm", "yaw deg", "width mm")):
        print(f"  {name:12s} p50 {np.percentile(arr[:, i], 50):5.2f}   "
              f"p95 {np.percentile(arr[:, i], 95):5.2f}   max {arr[:, i].max():5.2f}")
    print(f"  width bias   {np.mean(np.array(errs)[:, 2]):+5.2f} mm")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--noise", type=float, default=0.0, help="pixel noise std (0-255)")
    parser.add_argument("--scenario", type=Path, default=ROOT / "specs/scenarios/distractors.yaml")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--speed", type=float, default=0.1, help="belt speed (m/s)")
    args = parser.parse_args()
    cam = CellConfig().camera
    print(f"camera: {cam.width}x{cam.height}, fov {cam.fov_deg}°, pose xyz {cam.pose.xyz} "
          f"rpy {tuple(round(v, 4) for v in cam.pose.rpy)}; noise std {args.noise}")
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    scenario = scenario_for(args.scenario, args.noise, args.seed, args.speed)
    times, errs, counts = run_frames(scenario, args.frames)
    report("run", times)
    print(f"  {counts}")
    report_errors(errs)
    report("crowded", crowded_frames(args.noise, max(args.frames // 6, 20), args.seed))
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
