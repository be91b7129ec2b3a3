# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The interpreter's own cost, side by side with the `transitions` library's per-event cost.

redcube: a minimal agent — one control subsystem at 1 ms with three behaviours that cycle
A → B → C through an enum in memory, each one step long (so every step selects: three
initial conditions evaluated, one block called, memory written, the terminal condition
evaluated, freshness and commit handled).
transitions: an equivalent three-state machine A → B → C → A, each event guarded by a
condition callback.

The cost of the write checks (always on, see redcube/runtime/compiled.py): one subsystem
whose step writes N fields of memory, all of one kind (or of every kind, `mixed`), run
with the checks on and off in alternating rounds of the same process; the difference of
the step times divided by N is the cost of one checked write.

Run: python benchmarks/interpreter.py [--steps N] [--writes N]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

SPEC = """
redcube: 1
name: bench
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 1
        memory:
          state: {type: enum, values: [A, B, C], init: A}
          n: {type: int, init: 0}
        behaviours:
          InA:
            initial: state == A
            terminal: true
            transitions:
              - target: memory
                blocks: [{call: "redcube.agents.examples.counter:increment", in: {value: n}}]
                set: {state: {value: B}, n: next}
          InB:
            initial: state == B
            terminal: true
            transitions:
              - target: memory
                blocks: [{call: "redcube.agents.examples.counter:increment", in: {value: n}}]
                set: {state: {value: C}, n: next}
          InC:
            initial: state == C
            terminal: true
            transitions:
              - target: memory
                blocks: [{call: "redcube.agents.examples.counter:increment", in: {value: n}}]
                set: {state: {value: A}, n: next}
"""


def redcube_per_step_us(steps: int) -> float:
    from redcube.runtime.engine import Interpreter
    from redcube.spec.load import load_spec

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.yaml"
        path.write_text(SPEC)
        system = load_spec(path)
    interp = Interpreter(system)
    start = time.perf_counter()
    for _ in range(steps):
        interp.step()
    elapsed = time.perf_counter() - start
    assert interp.runners["c"].memory["n"] == steps
    return elapsed / steps * 1e6


WRITE_KINDS = {
    "float": "{type: float, init: 0.5}",
    "int": "{type: int, init: 3}",
    "bool": "{type: bool, init: true}",
    "enum": "{type: enum, values: [A, B, C], init: B}",
    "vector[6]": "{type: vector, size: 6, init: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}",
    "pose": "{type: pose, init: {xyz: [0.1, 0.2, 0.3], rpy: [0.1, 0.2, 0.3]}}",
}


def writes_spec(kind: str, n: int) -> str:
    """A spec whose one step writes `n` memory fields of `kind` (all kinds for 'mixed'),
    each copied from a source field of the same type; one behaviour, never reselected."""
    kinds = list(WRITE_KINDS) if kind == "mixed" else [kind]
    fields = [(f"f{i}", WRITE_KINDS[kinds[i % len(kinds)]]) for i in range(n)]
    memory = "".join(
        f"          {name}: {decl}\n          {name}_src: {decl}\n" for name, decl in fields
    )
    sets = ", ".join(f"{name}: {name}_src" for name, _ in fields)
    return f"""
redcube: 1
name: writes
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 1
        memory:
{memory}        behaviours:
          Copy:
            initial: true
            terminal: false
            transitions:
              - target: memory
                set: {{{sets}}}
"""


def load_text(text: str) -> Any:
    from redcube.spec.load import load_spec

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.yaml"
        path.write_text(text)
        return load_spec(path)


def step_us(system: Any, steps: int, *, check_writes: bool) -> float:
    """µs per interpreter tick, the runner's write checks on or off (the only difference
    between the two measures)."""
    from redcube.runtime.compiled import SubsystemRunner
    from redcube.runtime.engine import Interpreter

    interp = Interpreter(system)
    interp.runners["c"] = SubsystemRunner(system.subsystem("c"), check_writes=check_writes)
    for _ in range(200):  # warm up
        interp.step()
    start = time.perf_counter()
    for _ in range(steps):
        interp.step()
    return (time.perf_counter() - start) / steps * 1e6


def write_check_costs(writes: int, steps: int, rounds: int) -> None:
    """Print, per kind, the step time with the checks off and on, µs per write and ratio."""
    print(f"write checks: a step writing {writes} memory fields, {steps} steps x {rounds} rounds")
    print(f"{'kind':>10} {'off us/step':>12} {'on us/step':>11} {'us/write':>9} {'on/off':>7}")
    worst = 0.0
    for kind in [*WRITE_KINDS, "mixed"]:
        system = load_text(writes_spec(kind, writes))
        off, on = [], []
        for _ in range(rounds):  # alternate, so drift in the machine's speed hits both
            off.append(step_us(system, steps, check_writes=False))
            on.append(step_us(system, steps, check_writes=True))
        a, b = statistics.median(off), statistics.median(on)
        per_write = (b - a) / writes
        worst = max(worst, per_write)
        print(f"{kind:>10} {a:>12.2f} {b:>11.2f} {per_write:>9.3f} {b / a:>7.2f}")
    print(f"worst cost per checked write: {worst:.3f} us (budget 2 us)")


def transitions_per_event_us(events: int) -> float:
    from transitions import Machine

    class Model:
        n = 0

        def ok(self) -> bool:
            return self.n >= 0

        def count(self) -> None:
            self.n += 1

    model = Model()
    machine = Machine(model=model, states=["A", "B", "C"], initial="A", auto_transitions=False)
    for src, dst in (("A", "B"), ("B", "C"), ("C", "A")):
        machine.add_transition("next", src, dst, conditions="ok", after="count")
    start = time.perf_counter()
    for _ in range(events):
        model.next()
    elapsed = time.perf_counter() - start
    assert model.n == events
    return elapsed / events * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=30000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--writes", type=int, default=24, help="fields written per step")
    parser.add_argument("--write-steps", type=int, default=5000)
    args = parser.parse_args()
    ours, theirs, ratios = [], [], []
    for _ in range(args.rounds):  # alternate, so drift in the machine's speed hits both
        a = redcube_per_step_us(args.steps)
        b = transitions_per_event_us(args.steps)
        ours.append(a)
        theirs.append(b)
        ratios.append(a / b)
    print(
        f"redcube step (select of 3, 1 block, memory, terminal): median {statistics.median(ours):.2f} us "
        f"({1e6 / statistics.median(ours):,.0f} steps/s)"
    )
    print(
        f"transitions event (guarded, with callback):        median {statistics.median(theirs):.2f} us "
        f"({1e6 / statistics.median(theirs):,.0f} events/s)"
    )
    print(
        f"ratio redcube / transitions: median {statistics.median(ratios):.2f} "
        f"(min {min(ratios):.2f}, max {max(ratios):.2f}) over {args.rounds} alternating rounds"
    )
    print()
    write_check_costs(args.writes, args.write_steps, args.rounds)


if __name__ == "__main__":
    main()
