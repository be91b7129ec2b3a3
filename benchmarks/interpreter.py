# ruff: noqa: E501  (a benchmark's report lines read better unwrapped)
"""The interpreter's own cost, side by side with the `transitions` library's per-event cost.

redcube: a minimal agent — one control subsystem at 1 ms with three behaviours that cycle
A → B → C through an enum in memory, each one step long (so every step selects: three
initial conditions evaluated, one block called, memory written, the terminal condition
evaluated, freshness and commit handled).
transitions: an equivalent three-state machine A → B → C → A, each event guarded by a
condition callback.

Run: python benchmarks/interpreter.py [--steps N]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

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


if __name__ == "__main__":
    main()
