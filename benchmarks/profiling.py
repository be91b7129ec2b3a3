"""Where a simulated second of a run goes: the benchmarks' shared profiler."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

Progress = Callable[[int, Any], None]


def profiled(run: Callable[[Progress], dict[str, Any]]) -> tuple[float, dict[str, float], dict]:
    """Milliseconds per simulated second of each part of a run of the conveyor cell (wall
    clock: the interpreter times steps with it), profiled from the first progress report
    on. `run(progress)` makes the run, calling `progress`, and returns a dict with the
    simulated seconds under "sim". Returns the simulated seconds profiled, the parts, and
    what `run` returned."""
    from redcube.plant.cell import StepProfile

    seen: dict[str, Any] = {}

    def progress(t_ms: int, interp: Any) -> None:
        if "cell" not in seen:
            seen["cell"], seen["interp"], seen["t0"] = interp.plant.cell, interp, t_ms
            seen["w0"] = time.perf_counter()
            interp.plant.cell.profile = StepProfile()

    result = run(progress)
    wall = time.perf_counter() - seen["w0"]
    sim = result["sim"] - seen["t0"] / 1000
    parts = {f"plant {k}": v for k, v in seen["cell"].profile.seconds.items()}
    for name, times in seen["interp"].times.items():
        ns = np.frombuffer(times.ns, dtype=np.int64)
        parts[f"subsystem {name}"] = float(ns[int(seen["t0"] // times.period_ms) :].sum()) / 1e9
    parts["rest (interpreter, plant contract, checks)"] = wall - sum(parts.values())
    return sim, {k: v / sim * 1e3 for k, v in parts.items()}, result
