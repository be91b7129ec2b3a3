"""A counterexample as the scripted plant's scenario, and its replay by the interpreter.

The scenario gives every receptor channel the model sensed a `steps` timeline with the
values of the counterexample at the ticks it was sensed, and `duration_s` ends the run
just after the violating tick, so `redcube run SPEC --scenario FILE` replays the run.
`replay` does the same in-process and evaluates the property after every tick.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Any

import yaml

from redcube.check.engine import Counterexample
from redcube.check.props import NONE, Property
from redcube.expr.bound import Lit, Var
from redcube.expr.parse import And, Cmp, New, Node, Not, Or
from redcube.expr.smt import Arith
from redcube.spec import ir


def _plain(value: Any) -> Any:
    if isinstance(value, Fraction):
        return int(value) if value.denominator == 1 else float(value)
    return value


def scenario(cex: Counterexample) -> dict[str, Any]:
    """The scripted plant's scenario that gives the receptors the counterexample's inputs."""
    channels: dict[tuple[str, str], list[tuple[float, Any]]] = {}
    for tick, sensed in zip(cex.ticks, cex.sensed, strict=True):
        for key, value in sensed.items():
            channels.setdefault(key, []).append((tick * cex.base_ms / 1000, _plain(value)))
    devices: dict[str, dict[str, Any]] = {}
    for (device, channel), points in sorted(channels.items()):
        steps = []
        previous = points[0][1]
        for t, value in points[1:]:
            if value != previous:
                steps.append({"t": round(t, 6), "value": value})
                previous = value
        timeline: dict[str, Any] = {"initial": points[0][1], "steps": steps}
        if not steps:
            timeline = {"constant": points[0][1]}
        devices.setdefault(device, {})[channel] = timeline
    last = cex.ticks[-1] if cex.ticks else 0
    return {"seed": 0, "duration_s": (last + 1) * cex.base_ms / 1000, "devices": devices}


def write_scenario(cex: Counterexample, path: Path, prop: Property, spec: str) -> None:
    head = (
        f"# A counterexample of {prop.name}: {prop.statement}\n"
        f"# found by `redcube check` for {spec}; replay it with\n"
        f"#   redcube run {spec} --scenario {path}\n"
    )
    path.write_text(head + yaml.safe_dump(scenario(cex), sort_keys=False), encoding="utf-8")


# -- replay ------------------------------------------------------------------------------
def evaluate(node: Node, read: Any) -> Any:
    """A property's value, `read(ref)` giving each name's value now."""
    if isinstance(node, Lit):
        return node.value
    if isinstance(node, Var):
        return read(node.ref)
    if isinstance(node, New):
        return read(node)
    if isinstance(node, Not):
        return not evaluate(node.operand, read)
    if isinstance(node, And):
        return all(evaluate(p, read) for p in node.operands)
    if isinstance(node, Or):
        return any(evaluate(p, read) for p in node.operands)
    if isinstance(node, Arith):
        a, b = evaluate(node.left, read), evaluate(node.right, read)
        return a + b if node.op == "+" else a - b
    if isinstance(node, Cmp):
        a, b = evaluate(node.left, read), evaluate(node.right, read)
        return {
            "==": a == b,
            "!=": a != b,
            "<": a < b,
            "<=": a <= b,
            ">": a > b,
            ">=": a >= b,
        }[node.op]
    raise TypeError(node)


def replay(system: ir.System, path: Path, prop: Property) -> int | None:
    """Run `system` on the scripted plant with the scenario at `path` and return the first
    tick after which the property is broken (None when it never is, within the scenario)."""
    from redcube.plants.base import PlantRequest, spec_devices
    from redcube.plants.scripted import ScriptedPlant
    from redcube.runtime.engine import Interpreter

    commanded: dict[tuple[str, str], Any] = {}

    class _Recording(ScriptedPlant):
        def actuate(self, device: str, values: Any) -> None:
            super().actuate(device, values)
            for ch, v in values.items():
                commanded[(device, ch)] = v

    request = PlantRequest(
        params={},
        devices=spec_devices(system.devices),
        scenario=path,
        seed=None,
        gui=False,
        video=None,
        base_step_ms=system.base_step_ms,
        spec_file=system.file,
    )
    plant = _Recording(request)
    interp = Interpreter(system, plant=plant)
    from redcube.check.model import default

    def read(ref: Any) -> Any:
        if isinstance(ref, New):
            sub, _, buf = ref.buffer.rpartition(".")
            return interp.runners[sub].fresh[buf]
        if ref.kind == "memory":
            sub, _, name = ref.name.rpartition(".")
            return interp.runners[sub].memory[name]
        if ref.kind == "input":
            sub, _, buf = ref.name.rpartition(".")
            return interp.runners[sub].inputs[buf].get(ref.field, default(ref.vtype))
        if ref.kind == "device":
            d = system.devices[ref.name].inputs[ref.field]
            return commanded.get((ref.name, ref.field), default(d.vtype))
        if ref.kind == "active":
            active = interp.runners[ref.name].active
            return active if active is not None else NONE
        if ref.kind == "steps":
            return interp.runners[ref.name].steps
        return interp.t_ms / 1000

    end = plant.duration_ms() or 0
    ticks = -(-end // system.base_step_ms)
    if evaluate(prop.bad, read):
        return -1
    for _ in range(ticks):
        tick = interp.tick
        interp.step()
        if evaluate(prop.bad, read):
            return tick
    return None
