# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The fuzzer's long run: the test suite's mutations of the shipped specs and scenarios, for minutes.

Mutant i of seed S is drawn by `tests/fuzz/fuzz_strategies.py` from `random.Random("S:i")`
(the same strategies the tests give Hypothesis) and judged by `tests/fuzz/fuzz_harness.py`
in a worker process: `check_spec` (and every tenth spec through the CLI's validate, docs,
diagram or check), `load_scenario` (and the drawing of a valid scenario's faults) or
`ScriptedPlant.check` must answer within 10 s with a valid result or located diagnostics,
raise nothing else, run no code of the user's, start no process, write no file and read
none outside the spec's folder. A worker that does not
answer within a minute is killed (a hang) and replaced.

It prints the number of mutants and their outcomes — valid, located diagnostics, failures —
by target, and each kind of failure with the folders where its first reproducers are saved
(`--out`); `--replay FOLDER` judges a saved reproducer again. Exit 1 when anything failed.

Run: python benchmarks/fuzz.py --minutes 20 [--seed 0] [--out fuzz-failures] [--workers 1]
"""

from __future__ import annotations

import argparse
import collections
import multiprocessing as mp
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))

from fuzz_harness import (  # noqa: E402
    COMMANDS,
    HANG_S,
    Outcome,
    check_mutant,
    load_reproducer,
    save_reproducer,
)
from fuzz_strategies import Mutant, RandomChooser, make_mutant  # noqa: E402

CLI_EVERY = 10
HARD_S = 2 * HANG_S + 30
"""A worker silent for this long is killed: a hang that SIGALRM could not interrupt."""
KEEP = 3
"""Reproducers saved per kind of failure."""


def mutant_of(seed: int, index: int) -> Mutant:
    return make_mutant(RandomChooser(random.Random(f"{seed}:{index}")))


def command_of(index: int, mutant: Mutant) -> str | None:
    if index % CLI_EVERY or mutant.target not in ("spec", "companion"):
        return None
    return COMMANDS[(index // CLI_EVERY) % len(COMMANDS)]


def worker(conn: Any, seed: int, folder: str) -> None:
    """Judge mutants by index until told to stop (None)."""
    workspace = Path(folder) / "w"
    while True:
        index = conn.recv()
        if index is None:
            return
        mutant = mutant_of(seed, index)
        outcome = check_mutant(mutant, workspace, command=command_of(index, mutant))
        conn.send(
            (index, mutant.target, outcome.kind, outcome.signature, outcome.detail, outcome.seconds)
        )


class Worker:
    def __init__(self, context: Any, seed: int, folder: str) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(target=worker, args=(child, seed, folder), daemon=True)
        self.process.start()
        self.index: int | None = None
        self.since = 0.0

    def give(self, index: int) -> None:
        self.index, self.since = index, time.monotonic()
        self.conn.send(index)

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.process.join(5)
        if self.process.is_alive():
            self.process.kill()


class Tally:
    def __init__(self, out: Path) -> None:
        self.out = out
        self.kinds: collections.Counter[str] = collections.Counter()
        self.by_target: dict[str, collections.Counter[str]] = collections.defaultdict(
            collections.Counter
        )
        self.failures: collections.Counter[str] = collections.Counter()
        self.saved: dict[str, list[Path]] = collections.defaultdict(list)
        self.seconds: list[float] = []

    def add(self, seed: int, index: int, target: str, outcome: Outcome) -> None:
        self.kinds[outcome.kind] += 1
        self.by_target[target][outcome.kind] += 1
        self.seconds.append(outcome.seconds)
        if outcome.failed:
            self.failures[outcome.signature] += 1
            if len(self.saved[outcome.signature]) < KEEP:
                path = save_reproducer(mutant_of(seed, index), outcome, self.out)
                (path / "index.txt").write_text(f"seed {seed}, mutant {index}\n")
                self.saved[outcome.signature].append(path)
                print(f"  failure: {outcome.signature} (mutant {index}) -> {path}", flush=True)

    @property
    def total(self) -> int:
        return sum(self.kinds.values())

    def line(self) -> str:
        k = self.kinds
        return f"{self.total} mutants: {k['valid']} valid, {k['diagnostics']} located diagnostics, {k['failure']} failures"


def run(minutes: float, seed: int, out: Path, workers: int) -> int:
    context = mp.get_context("spawn")
    tally = Tally(out)
    deadline = time.monotonic() + minutes * 60
    started = time.monotonic()
    print(
        f"fuzzing for {minutes:g} min (seed {seed}, {workers} worker{'s' * (workers != 1)}), reproducers to {out}/",
        flush=True,
    )
    with tempfile.TemporaryDirectory(prefix="redcube-fuzz-") as scratch:
        pool = [Worker(context, seed, f"{scratch}/{n}") for n in range(workers)]
        next_index, last_print = 0, time.monotonic()
        for w in pool:
            w.give(next_index)
            next_index += 1
        while pool:
            for slot, w in enumerate(pool):
                result = None
                if w.conn.poll(0.05):
                    try:
                        result = w.conn.recv()
                    except (EOFError, OSError):  # the worker ended (a crash in C code?)
                        result = (
                            w.index,
                            None,
                            "failure",
                            "worker died",
                            "the worker process ended",
                            0.0,
                        )
                        w = Worker(context, seed, f"{scratch}/{next_index}")
                elif time.monotonic() - w.since > HARD_S:
                    w.process.kill()
                    w.process.join()
                    detail = f"no answer in {HARD_S:g} s: the worker was killed"
                    result = (w.index, None, "failure", "hang (worker killed)", detail, HARD_S)
                    w = Worker(context, seed, f"{scratch}/{next_index}")
                if result is None:
                    continue
                index, target, kind, signature, detail, seconds = result
                target = target or mutant_of(seed, index).target
                tally.add(seed, index, target, Outcome(kind, detail, signature, seconds))
                if time.monotonic() < deadline:
                    w.give(next_index)
                    next_index += 1
                    pool[slot] = w
                else:
                    w.stop()
                    pool[slot] = None
            pool = [w for w in pool if w is not None]
            if time.monotonic() - last_print > 30:
                elapsed = time.monotonic() - started
                print(
                    f"  [{int(elapsed // 60)}:{int(elapsed % 60):02d}] {tally.line()}", flush=True
                )
                last_print = time.monotonic()
    elapsed = time.monotonic() - started
    return report(tally, elapsed, seed)


def report(tally: Tally, elapsed: float, seed: int) -> int:
    k = tally.kinds
    rate = tally.total / elapsed if elapsed else 0.0
    print(f"mutants: {tally.total} in {elapsed / 60:.1f} min ({rate:.1f} per second), seed {seed}")
    print(f"  valid: {k['valid']}")
    print(f"  located diagnostics: {k['diagnostics']}")
    print(
        f"  failures: {k['failure']} ({len(tally.failures)} kind{'s' * (len(tally.failures) != 1)})"
    )
    if tally.seconds:
        s = sorted(tally.seconds)
        print(
            f"  CPU seconds per mutant: median {statistics.median(s):.3f}, p99 {s[int(0.99 * (len(s) - 1))]:.3f}, max {s[-1]:.3f}"
        )
    print("by target:")
    for target, counts in sorted(tally.by_target.items()):
        n = sum(counts.values())
        print(
            f"  {target:<10} {n:>6}: {counts['valid']} valid, {counts['diagnostics']} located diagnostics, {counts['failure']} failures"
        )
    if tally.failures:
        print("failures (count, kind, reproducers):")
        for signature, count in tally.failures.most_common():
            print(f"  {count:>5}  {signature}")
            for path in tally.saved[signature]:
                print(f"         {path}")
    return 1 if tally.failures else 0


def replay(folders: list[Path]) -> int:
    failed = 0
    for folder in folders:
        mutant = load_reproducer(folder)
        with tempfile.TemporaryDirectory(prefix="redcube-replay-") as scratch:
            outcome = check_mutant(mutant, Path(scratch) / "w")
        print(
            f"{folder}: {outcome.kind}{': ' + outcome.signature if outcome.failed else ''} ({outcome.seconds:.2f} s)"
        )
        if outcome.failed:
            failed += 1
            print(outcome.detail)
    return 1 if failed else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=20.0, help="how long to fuzz")
    parser.add_argument(
        "--seed", type=int, default=0, help="mutant i is drawn from random.Random('SEED:i')"
    )
    parser.add_argument(
        "--out", type=Path, default=Path("fuzz-failures"), help="where reproducers are saved"
    )
    parser.add_argument(
        "--workers", type=int, default=1, help="worker processes (the machine is shared)"
    )
    parser.add_argument(
        "--replay", type=Path, nargs="+", metavar="FOLDER", help="judge saved reproducers again"
    )
    args = parser.parse_args()
    if args.replay:
        return replay(args.replay)
    if args.minutes < 0 or args.workers < 1:
        parser.error("--minutes must be at least 0 and --workers at least 1")
    return run(args.minutes, args.seed, args.out, args.workers)


if __name__ == "__main__":
    sys.exit(main())
