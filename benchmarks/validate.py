# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""`redcube validate` on every shipped spec, before and after the SMT solver, side by side.

Each spec (specs/**/*.yaml, and the bad-spec corpus's sixteen_atoms.yaml and
memory_threshold_overlap.yaml) is validated in a fresh process by this tree's redcube and
by the one of `--before` (default 9d15103, the last commit that proved by enumeration),
checked out in a temporary git worktree; each figure is the best of `--rounds` wall
times, with a time limit of `--limit` seconds (printed as "> limit").

Run: python benchmarks/validate.py [--before REV] [--rounds 3] [--limit 120]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def timed(tree: Path, spec: Path, limit: float) -> float | None:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    start = time.perf_counter()
    try:
        subprocess.run(
            [sys.executable, "-m", "redcube.cli", "validate", "-q", str(spec)],
            cwd=tree,
            env=env,
            capture_output=True,
            timeout=limit,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return None
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="9d15103")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--limit", type=float, default=120.0)
    args = parser.parse_args()
    specs = sorted(ROOT.glob("specs/**/*.yaml"))
    specs = [s for s in specs if "scenario" not in s.parts and "scenarios" not in s.parts]
    specs += [
        ROOT / "tests/spec/bad/sixteen_atoms.yaml",
        ROOT / "tests/spec/bad/memory_threshold_overlap.yaml",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        before = Path(tmp) / "before"
        subprocess.run(
            ["git", "worktree", "add", "--detach", str(before), args.before],
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
        try:
            print(f"{'spec':52} {'before (s)':>12} {'after (s)':>12}")
            for spec in specs:
                figures = []
                for tree in (before, ROOT):
                    times = [timed(tree, spec, args.limit) for _ in range(args.rounds)]
                    done = [t for t in times if t is not None]
                    figures.append(f"{min(done):.2f}" if done else f"> {args.limit:g}")
                print(f"{str(spec.relative_to(ROOT)):52} {figures[0]:>12} {figures[1]:>12}")
        finally:
            subprocess.run(
                ["git", "worktree", "remove", "--force", str(before)],
                cwd=ROOT,
                check=False,
                capture_output=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
