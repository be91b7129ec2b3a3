"""Checking a spec's use of a plant, before anything runs: its devices against the plant's
declared devices, then the plant's own check of its parameters and scenario.

Every problem is a `Problem` at a place in the spec (or a `Diagnostic` in the scenario
file); a plant whose class raises while declaring or checking is reported the same way,
since a spec that validates must not fail at `run` for a reason `validate` could see.
"""

from __future__ import annotations

from collections.abc import Mapping

from redcube.errors import Diagnostic
from redcube.plants.base import REAL_EFFECTOR, DeviceDecl, Plant, PlantRequest, Problem
from redcube.spec.source import did_you_mean
from redcube.spec.types import REGISTRY, ValueType


def check_plant_use(
    cls: type[Plant], model: str, request: PlantRequest
) -> list[Problem | Diagnostic]:
    """Every problem of running the request's devices and scenario on `cls`."""
    try:
        declared = dict(cls.declare_devices(request.params, request.devices))
        for decl in declared.values():
            if not isinstance(decl, DeviceDecl):
                raise TypeError(f"declared a device as {type(decl).__name__}, not DeviceDecl")
    except Exception as exc:
        return [_raised(model, "declaring its devices", exc)]
    problems: list[Problem | Diagnostic] = []
    for name, device in request.devices.items():
        problems += _device_problems(model, name, device, declared)
    if problems:
        return problems
    try:
        return list(cls.check(request))
    except Exception as exc:
        return [_raised(model, "checking its parameters and scenario", exc)]


def _raised(model: str, doing: str, exc: Exception) -> Problem:
    return Problem(
        ("plant", "model"),
        f"plant '{model}' raised {type(exc).__name__} while {doing}: {exc}",
        hint="this is a fault of the plant's code",
    )


def _device_problems(
    model: str, name: str, device: object, declared: Mapping[str, DeviceDecl]
) -> list[Problem]:
    from redcube.plants.base import SpecDevice

    assert isinstance(device, SpecDevice)
    at = ("devices", name)
    decl = declared.get(name)
    if decl is None:
        return [
            Problem(
                at,
                f"plant '{model}' has no device '{name}'",
                hint=did_you_mean(name, declared)
                or f"its devices are: {', '.join(declared) or 'none'}",
                key=True,
            )
        ]
    if decl.kind != device.kind:
        return [
            Problem(
                at + ("kind",),
                f"device '{name}' of plant '{model}' is a {_kind(decl.kind)}, "
                f"not a {_kind(device.kind)}",
                hint=f"kind: {decl.kind}",
            )
        ]
    problems = []
    if decl.periods is not None and device.period_ms not in decl.periods:
        served = ", ".join(f"{p} ms" for p in decl.periods)
        nearest = min(decl.periods, key=lambda p: (abs(p - device.period_ms), p))
        problems.append(
            Problem(
                at + ("period_ms",),
                f"plant '{model}' serves device '{name}' every {served}, "
                f"not every {device.period_ms} ms",
                hint=f"period_ms: {nearest}",
            )
        )
    for side in ("inputs", "outputs"):
        problems += _channel_problems(model, name, side, getattr(device, side), getattr(decl, side))
    if decl.params is not None:
        for key in device.params:
            if key not in decl.params:
                problems.append(
                    Problem(
                        at + ("params", key),
                        f"plant '{model}' reads no parameter '{key}' of device '{name}'",
                        hint=did_you_mean(key, decl.params)
                        or (
                            "it reads: " + ", ".join(decl.params)
                            if decl.params
                            else "it reads no parameters of this device"
                        ),
                        key=True,
                    )
                )
    return problems


def _channel_problems(
    model: str,
    device: str,
    side: str,
    spec: Mapping[str, ValueType],
    plant: Mapping[str, ValueType],
) -> list[Problem]:
    at = ("devices", device, side)
    verb = "takes" if side == "inputs" else "gives"
    problems = []
    meant = set()  # declared channels an unknown one was probably meant to be
    for ch in spec:
        if ch not in plant:
            close = [c for c in plant if c not in spec and did_you_mean(ch, [c])]
            meant.update(close[:1])
            problems.append(
                Problem(
                    at + (ch,),
                    f"device '{device}' of plant '{model}' {verb} no channel '{ch}'",
                    hint=did_you_mean(ch, plant) or f"it {verb}: {', '.join(plant) or 'nothing'}",
                    key=True,
                )
            )
    for ch, vtype in plant.items():
        if ch in meant:
            continue
        if ch not in spec:
            problems.append(
                Problem(
                    at if spec else ("devices", device),
                    f"device '{device}' lacks the channel '{ch}' ({vtype}) that plant "
                    f"'{model}' {verb}",
                    hint=f"declare it under {side}: {ch}: {_yaml(vtype)}",
                )
            )
            continue
        problem = _type_problem(spec[ch], vtype)
        if problem is not None:
            key, message = problem
            problems.append(
                Problem(
                    at + (ch, key),
                    f"channel '{device}.{ch}': {message} (plant '{model}' {verb} {vtype})",
                    hint=f"{ch}: {_yaml(vtype)}",
                )
            )
    return problems


def _type_problem(spec: ValueType, plant: ValueType) -> tuple[str, str] | None:
    """(the spec key to blame, what differs), or None when the channel fits."""
    if plant.kind == "any":
        return None
    if spec.kind != plant.kind:
        return "type", f"type {spec.kind} is not {plant.kind}"
    if (spec.unit or None) != (plant.unit or None):
        return "unit", f"unit {spec.unit or 'none'} is not {plant.unit or 'none'}"
    kind = REGISTRY.get(plant.kind)  # which details the type declares
    if kind is None:
        return None
    if kind.sized and plant.size is not None and spec.size != plant.size:
        return "size", f"size {spec.size} is not {plant.size}"
    if kind.has_values and plant.values and tuple(spec.values) != tuple(plant.values):
        return "values", f"values {list(spec.values)} are not {list(plant.values)}"
    if kind.has_shape and plant.shape is not None and spec.shape != plant.shape:
        shown = list(spec.shape) if spec.shape else "undeclared"
        return "shape", f"shape {shown} is not {list(plant.shape)}"
    return None


def _yaml(vtype: ValueType) -> str:
    parts = [f"type: {vtype.kind}"]
    if vtype.unit:
        parts.append(f"unit: {vtype.unit}")
    if vtype.size is not None:
        parts.append(f"size: {vtype.size}")
    if vtype.values:
        parts.append(f"values: [{', '.join(vtype.values)}]")
    if vtype.shape is not None:
        parts.append(f"shape: [{', '.join(str(s) for s in vtype.shape)}]")
    return "{" + ", ".join(parts) + "}"


def _kind(kind: str) -> str:
    return "real effector" if kind == REAL_EFFECTOR else "real receptor"
