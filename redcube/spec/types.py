"""Value types of the spec language: one object per type, in one registry (`REGISTRY`).

Everything redcube knows of a value type is its `Kind`: the details a field of it declares
(size, values, shape, unit), how a YAML literal is read, its default, whether a run-time
value conforms (finiteness included), the fast write check, the copy that keeps a peer
from aliasing it, its JSON form in traces and reports and back, the comparisons a
condition may make of it and the solver sort it is proved in, how the description writes
it (text and LaTeX), and how a plot splits it into numbers. The spec models, the builder,
the condition language, the checker, the runtime, the exports, the scripted plant and the
views ask the registry; none of them names a type. A new type is one `Kind` here, added
to `REGISTRY`.

Run-time representations: float → float, int → int, bool → bool, enum → str (one of the
declared values), pose → pinocchio.SE3, vector → numpy float array of the declared size,
image → numpy uint8 array (H, W, 3), twist → pinocchio.Motion (linear m/s, angular rad/s).
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import pinocchio as pin

Checker = Callable[[Any], Any]
"""A field's write check: the value back when it fits, else whatever `refuse` does."""


@dataclass(frozen=True)
class ValueType:
    """A declared type: kind plus the details that kind needs (unit, size, values, shape)."""

    kind: str
    unit: str | None = None
    size: int | None = None  # vector length
    values: tuple[str, ...] = ()  # enum values
    shape: tuple[int, ...] | None = None  # image shape

    def __str__(self) -> str:
        text = kind_of(self).describe(self)
        return f"{text} [{self.unit}]" if self.unit else text

    @property
    def is_numeric(self) -> bool:
        return kind_of(self).numeric


@dataclass(frozen=True)
class PlotGroup:
    """Components of a whole value drawn on the same axes: their names, the unit when the
    field names none, and what the panel's title adds ('yaw' for a pose's second panel)."""

    names: tuple[str, ...]
    unit: str | None = None
    title: str = ""
    entity: str = ""
    """The group's name under the field's in a Rerun recording ('' for the field's own)."""


EQUALITY = ("==", "!=")
ORDER = ("==", "!=", "<", "<=", ">", ">=")


class Kind:
    """One value type. The defaults are those of a type with no literal, no comparison and
    no JSON form of its own; each type overrides what it has."""

    name = ""
    representation = ""
    """The run-time representation, in words."""
    comparisons: tuple[str, ...] = ()
    """The operators a condition may apply to two values of this type."""
    numeric = False
    """Compared with any numeric type (an int with a float), units permitting."""
    enumerable = False
    """A finite domain the checker can enumerate."""
    smt: str | None = None
    """The solver sort a condition reads it as: 'bool', 'int', 'real', 'enum', or None."""
    scalar = False
    """One number or name (a CSV column, a step curve)."""
    sized = False
    """Declares `size` (required), and block ports may write `name[N]`."""
    has_values = False
    """Declares `values` (required)."""
    has_shape = False
    """May declare `shape`."""
    has_literal = True
    """Has a literal form (an `init`, a `{value: ...}`, a scripted constant)."""
    field = True
    """May be a field's type (False: block ports only)."""
    accepts_kinds: tuple[str, ...] = ()
    """Other kinds whose values may be passed where this one is declared."""
    fixed_unit: str | None = None
    """The unit of every value of this type, when the type fixes it."""
    exact_types: tuple[type, ...] = ()
    """Python types whose every instance is of this type's representation (a fast `owner`)."""

    def describe(self, vtype: ValueType) -> str:
        """The type without its unit: 'vector[6]', 'enum{A, B}'."""
        return self.name

    def details_problem(self, vtype: ValueType) -> str | None:
        """A field's details the type refuses (beyond size, values, shape), or None."""
        return None

    def fits(self, port: ValueType, value: ValueType) -> bool:
        """Whether the details of `value` (same kind) fit the port's."""
        return True

    def literal(self, vtype: ValueType, data: Any) -> Any:
        raise ValueError(f"{'an' if self.name[:1] in 'aeiou' else 'a'} {self.name} "
                         "has no literal form")

    def default(self, vtype: ValueType) -> Any:
        """The type's zero: a memory field without `init`, a channel without a timeline."""
        return None

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        """A fast check of the common representation (sound, never complete: what it does
        not accept goes to `refuse`); None when the type has none."""
        return None

    def owns(self, value: Any) -> bool:
        """Whether a run-time value is of this type's representation (for JSON, copies)."""
        return False

    def to_json(self, value: Any) -> Any:
        return value

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        """The run-time value of a JSON form (ValueError when it is none)."""
        return self.literal(vtype, data)

    def json_owns(self, data: Any) -> bool:
        """Whether a JSON value looks like this type's (a trace without a layout)."""
        return False

    def copy(self, value: Any) -> Any:
        return value

    def text(self, value: Any) -> str:
        """A run-time value as the spec would write it."""
        return str(value)

    def latex(self, value: Any, written: str) -> str:
        """A constant as the formal description writes it; `written` is its YAML text."""
        return "\\mathrm{" + written.replace("_", "\\_") + "}"

    def unit_text(self, vtype: ValueType) -> str | None:
        return vtype.unit or self.fixed_unit

    # -- plots of traced values -------------------------------------------------------
    plottable = False
    angles: tuple[str, ...] = ()
    """Components that are angles in radians: plotted unwrapped, in degrees."""

    def components(self, size: int | None) -> tuple[str, ...]:
        """The names of a value's components (`--field X.NAME`); () when it has none."""
        return ()

    def columns(self, data: list[Any]) -> tuple[str, ...]:
        """The labels of the numbers a plot makes of these traced values (one per column)."""
        return ("",)

    def column_of(self, component: str, columns: tuple[str, ...]) -> int:
        return columns.index(component)

    def numbers(self, data: Any, width: int) -> list[float]:
        """A traced value's `width` numbers (NaN where it has none)."""
        return [to_number(data)]

    def plot_groups(self, columns: tuple[str, ...]) -> tuple[PlotGroup, ...]:
        """How a whole value is drawn: one panel per group."""
        return (PlotGroup(columns),)

    def levels(self, declared: tuple[str, ...]) -> tuple[str, ...]:
        """The levels of a step curve over names (an enumerable type), in order."""
        return declared

    def level(self, data: Any) -> str:
        """A traced value as one of `levels`."""
        return str(data)


def to_number(value: Any) -> float:
    """A traced number as a float (NaN for what is not one)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _number_json(number: float) -> Any:
    return round(number, 9) if math.isfinite(number) else str(number)  # JSON has no NaN


def _number_text(value: float) -> str:
    text = f"{value:.6g}"
    return "0" if text == "-0" else text


def _floats(data: Any, n: int, what: str) -> np.ndarray:
    if not isinstance(data, list) or len(data) != n:
        raise ValueError(f"{what} must be a list of {n} numbers")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data):
        raise ValueError(f"{what} must be a list of {n} numbers")
    arr = np.array(data, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite")
    return arr


def _first_bad(array: np.ndarray) -> str:
    """'nan at [2]': the first element that is not finite, and where."""
    index = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
    return f"{float(array[index])!r} at [{', '.join(map(str, index))}]"


def _traced_floats(data: Any, n: int) -> np.ndarray:
    """n numbers of a trace's JSON list ('nan' and 'inf' read back); ValueError otherwise."""
    if not isinstance(data, list) or len(data) != n:
        raise ValueError(f"expected a list of {n} numbers")
    return np.array([float(v) for v in data], dtype=float)


_F64 = np.dtype(np.float64)
_U8 = np.dtype(np.uint8)
_ndarray, _SE3, _Motion, _isfinite = np.ndarray, pin.SE3, pin.Motion, math.isfinite


class FloatKind(Kind):
    exact_types = (float,)
    name = "float"
    representation = "float (finite)"
    comparisons = ORDER
    numeric = True
    smt = "real"
    scalar = True
    accepts_kinds = ("int",)
    plottable = True

    def literal(self, vtype: ValueType, data: Any) -> Any:
        if isinstance(data, bool) or not isinstance(data, (int, float)) or not math.isfinite(data):
            raise ValueError(f"expected a finite number, got {data!r}")
        return float(data)

    def default(self, vtype: ValueType) -> Any:
        return 0.0

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if isinstance(value, bool) or not isinstance(value, (float, int, np.floating, np.integer)):
            return f"expected float, got {type(value).__name__}"
        if isinstance(value, (float, np.floating)) and not np.isfinite(value):
            return f"expected a finite float, got {float(value)!r}"
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        def check(v: Any) -> Any:
            if (type(v) is float and v - v == 0.0) or type(v) is int:
                return v
            return refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, (float, np.floating))

    def to_json(self, value: Any) -> Any:
        return _number_json(float(value))

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        return to_number(data)

    def text(self, value: Any) -> str:
        return _number_text(float(value)) if isinstance(value, float) else str(value)

    def latex(self, value: Any, written: str) -> str:
        return written


class IntKind(Kind):
    exact_types = (int,)
    name = "int"
    representation = "int"
    comparisons = ORDER
    numeric = True
    smt = "int"
    scalar = True
    plottable = True

    def literal(self, vtype: ValueType, data: Any) -> Any:
        if isinstance(data, bool) or not isinstance(data, int):
            raise ValueError(f"expected an integer, got {data!r}")
        return int(data)

    def default(self, vtype: ValueType) -> Any:
        return 0

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            return f"expected int, got {type(value).__name__}" + (
                f" {float(value)!r}" if isinstance(value, (float, np.floating)) else ""
            )
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        def check(v: Any) -> Any:
            return v if type(v) is int else refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))

    def to_json(self, value: Any) -> Any:
        return int(value)

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        if isinstance(data, bool) or not isinstance(data, int):
            raise ValueError(f"expected an integer, got {data!r}")
        return data

    def latex(self, value: Any, written: str) -> str:
        return written


class BoolKind(Kind):
    exact_types = (bool,)
    name = "bool"
    representation = "bool"
    comparisons = EQUALITY
    enumerable = True
    smt = "bool"
    scalar = True
    plottable = True

    def literal(self, vtype: ValueType, data: Any) -> Any:
        if not isinstance(data, bool):
            raise ValueError(f"expected true or false, got {data!r}")
        return data

    def default(self, vtype: ValueType) -> Any:
        return False

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if isinstance(value, (bool, np.bool_)):
            return None
        return f"expected bool, got {type(value).__name__}"

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        def check(v: Any) -> Any:
            return v if type(v) is bool else refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, (bool, np.bool_))

    def to_json(self, value: Any) -> Any:
        return bool(value)

    def json_owns(self, data: Any) -> bool:
        return isinstance(data, bool)

    def levels(self, declared: tuple[str, ...]) -> tuple[str, ...]:
        return ("false", "true")

    def level(self, data: Any) -> str:
        return str(data).lower()

    def text(self, value: Any) -> str:
        return "true" if value else "false"

    def latex(self, value: Any, written: str) -> str:
        return "\\mathrm{" + ("true" if value else "false") + "}"


class EnumKind(Kind):
    exact_types = (str,)
    name = "enum"
    representation = "str, one of the declared values"
    comparisons = EQUALITY
    enumerable = True
    smt = "enum"
    scalar = True
    has_values = True
    plottable = True

    def describe(self, vtype: ValueType) -> str:
        return "enum{" + ", ".join(vtype.values) + "}" if vtype.values else "enum"

    def fits(self, port: ValueType, value: ValueType) -> bool:
        return not (port.values and value.values and set(value.values) - set(port.values))

    def literal(self, vtype: ValueType, data: Any) -> Any:
        if data not in vtype.values:
            raise ValueError(f"expected one of {', '.join(vtype.values)}, got {data!r}")
        return str(data)

    def default(self, vtype: ValueType) -> Any:
        return vtype.values[0] if vtype.values else None

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if not isinstance(value, str):
            return f"expected an enum value (str), got {type(value).__name__}"
        if vtype.values and value not in vtype.values:
            return f"expected one of {', '.join(vtype.values)}, got {value!r}"
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        values = frozenset(vtype.values)

        def check(v: Any) -> Any:
            return v if type(v) is str and v in values else refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, str)

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        if not isinstance(data, str):
            raise ValueError(f"expected an enum value, got {data!r}")
        return data

    def json_owns(self, data: Any) -> bool:
        return isinstance(data, str) and data not in ("nan", "inf", "-inf")


POSE_PARTS = ("x", "y", "z", "roll", "pitch", "yaw")


def pose_from_yaml(data: Any) -> pin.SE3:
    """A pose written as 'identity', or {xyz, rpy | rpy_deg | quat (x, y, z, w)}."""
    if data == "identity":
        return pin.SE3.Identity()
    if not isinstance(data, dict):
        raise ValueError(
            "a pose is 'identity' or a mapping with 'xyz' and 'rpy', 'rpy_deg' or 'quat'"
        )
    allowed = {"xyz", "rpy", "rpy_deg", "quat"}
    extra = set(data) - allowed
    if extra:
        raise ValueError(f"unknown pose key '{sorted(extra)[0]}'; allowed: xyz, rpy, rpy_deg, quat")
    xyz = _floats(data.get("xyz", [0.0, 0.0, 0.0]), 3, "xyz")
    rotations = [k for k in ("rpy", "rpy_deg", "quat") if k in data]
    if len(rotations) > 1:
        raise ValueError("give the rotation once: rpy, rpy_deg or quat")
    if not rotations:
        rot = np.eye(3)
    elif rotations[0] == "quat":
        x, y, z, w = _floats(data["quat"], 4, "quat")
        norm = math.sqrt(x * x + y * y + z * z + w * w)
        if abs(norm - 1.0) > 1e-3:
            raise ValueError(f"quat must be a unit quaternion (x, y, z, w); its norm is {norm:.4f}")
        rot = pin.Quaternion(w / norm, x / norm, y / norm, z / norm).toRotationMatrix()
    else:
        rpy = _floats(data[rotations[0]], 3, rotations[0])
        if rotations[0] == "rpy_deg":
            rpy = np.radians(rpy)
        rot = pin.rpy.rpyToMatrix(*rpy)
    return pin.SE3(rot, xyz)


def pose_parts(value: Any) -> list[float]:
    """x, y, z, roll, pitch, yaw (rad, ZYX) of a traced pose."""
    try:
        x, y, z = (float(v) for v in value["xyz"])
        qx, qy, qz, qw = (float(v) for v in value["quat"])
    except (TypeError, KeyError, ValueError):
        return [math.nan] * 6
    roll = math.atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (qw * qy - qz * qx))))
    yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    return [x, y, z, roll, pitch, yaw]


class PoseKind(Kind):
    exact_types = (pin.SE3,)
    name = "pose"
    representation = "pinocchio.SE3 (finite)"
    plottable = True

    def literal(self, vtype: ValueType, data: Any) -> Any:
        return pose_from_yaml(data)

    def default(self, vtype: ValueType) -> Any:
        return pin.SE3.Identity()

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if not isinstance(value, pin.SE3):
            return f"expected pinocchio.SE3, got {type(value).__name__}"
        for part in ("translation", "rotation"):
            if not np.all(np.isfinite(getattr(value, part))):
                return f"expected a finite pose, its {part} has {_first_bad(getattr(value, part))}"
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        def check(v: Any) -> Any:
            return v if type(v) is _SE3 and v.isApprox(v) else refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, pin.SE3)

    def to_json(self, value: Any) -> Any:
        q = pin.Quaternion(value.rotation).coeffs()  # x, y, z, w
        return {"xyz": [round(float(v), 9) for v in value.translation],
                "quat": [round(float(v), 9) for v in q]}

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        if not isinstance(data, dict) or set(data) != {"xyz", "quat"}:
            raise ValueError("a traced pose is {xyz, quat}")
        x, y, z, w = _traced_floats(data["quat"], 4)
        rot = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
        return pin.SE3(rot, _traced_floats(data["xyz"], 3))

    def json_owns(self, data: Any) -> bool:
        return isinstance(data, dict) and "xyz" in data

    def copy(self, value: Any) -> Any:
        return pin.SE3(value)

    def text(self, value: Any) -> str:
        xyz = [float(v) for v in value.translation]
        rpy = [math.degrees(float(v)) for v in pin.rpy.matrixToRpy(value.rotation)]
        if np.allclose(xyz, 0.0, atol=1e-12) and np.allclose(value.rotation, np.eye(3),
                                                             atol=1e-12):
            return "identity"
        return ("xyz [" + ", ".join(_number_text(v) for v in xyz) + "] m, rpy [" +
                ", ".join(_number_text(round(v, 6)) for v in rpy) + "]°")

    def latex(self, value: Any, written: str) -> str:
        return "\\mathbf{1}" if written == "identity" else super().latex(value, written)

    angles = POSE_PARTS[3:]

    def components(self, size: int | None) -> tuple[str, ...]:
        return POSE_PARTS

    def columns(self, data: list[Any]) -> tuple[str, ...]:
        return POSE_PARTS

    def numbers(self, data: Any, width: int) -> list[float]:
        return pose_parts(data)

    def plot_groups(self, columns: tuple[str, ...]) -> tuple[PlotGroup, ...]:
        return (PlotGroup(("x", "y", "z"), "m", entity="position"),
                PlotGroup(("yaw",), "deg", "yaw", entity="yaw_deg"))


VECTOR_NAMES = ("x", "y", "z")
"""Names of a vector's components when it has at most three."""


class VectorKind(Kind):
    name = "vector"
    representation = "numpy float array of the declared size (finite)"
    sized = True
    plottable = True

    def describe(self, vtype: ValueType) -> str:
        return f"vector[{vtype.size}]" if vtype.size else "vector"

    def fits(self, port: ValueType, value: ValueType) -> bool:
        return not (port.size and value.size and port.size != value.size)

    def literal(self, vtype: ValueType, data: Any) -> Any:
        return _floats(data, vtype.size or len(data) if isinstance(data, list) else -1, "vector")

    def default(self, vtype: ValueType) -> Any:
        return np.zeros(vtype.size or 0)

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if not isinstance(value, np.ndarray) or value.ndim != 1:
            return f"expected a 1-D numpy array, got {type(value).__name__}" + (
                f" of shape {value.shape}" if isinstance(value, np.ndarray) else ""
            )
        if vtype.size and value.shape[0] != vtype.size:
            return f"expected {vtype.size} elements, got {value.shape[0]}"
        if value.dtype.kind not in "fiu":
            return f"expected an array of numbers, got dtype {value.dtype}"
        if not np.all(np.isfinite(value)):
            return f"expected finite elements, got {_first_bad(value)}"
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        if not vtype.size:
            return None
        shape = (vtype.size,)

        def check(v: Any) -> Any:
            if (
                type(v) is _ndarray
                and v.shape == shape
                and v.dtype is _F64
                and _isfinite(sum(v.tolist()))
            ):
                return v
            return refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, np.ndarray) and not _is_image(value)

    def to_json(self, value: Any) -> Any:
        return [_number_json(x) for x in map(float, value.ravel())]

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        if not isinstance(data, list):
            raise ValueError("a traced vector is a list of numbers")
        return _traced_floats(data, vtype.size or len(data))

    def json_owns(self, data: Any) -> bool:
        return isinstance(data, list)

    def copy(self, value: Any) -> Any:
        return value.copy()

    def text(self, value: Any) -> str:
        return "[" + ", ".join(_number_text(float(v)) for v in value) + "]"

    def components(self, size: int | None) -> tuple[str, ...]:
        n = size if isinstance(size, int) and size > 0 else 3
        return tuple(str(i) for i in range(n)) + (VECTOR_NAMES if n <= 3 else ())

    def columns(self, data: list[Any]) -> tuple[str, ...]:
        width = max((len(v) for v in data if isinstance(v, list)), default=0)
        return VECTOR_NAMES[:width] if width <= 3 else tuple(str(i) for i in range(width))

    def column_of(self, component: str, columns: tuple[str, ...]) -> int:
        return columns.index(component) if component in columns else int(component)

    def numbers(self, data: Any, width: int) -> list[float]:
        row = [to_number(x) for x in data] if isinstance(data, list) else []
        return (row + [math.nan] * width)[:width]


def _is_image(value: np.ndarray) -> bool:
    return value.dtype == np.uint8 and value.ndim == 3


class ImageKind(Kind):
    name = "image"
    representation = "numpy uint8 array (H, W, 3)"
    has_shape = True
    has_literal = False

    def describe(self, vtype: ValueType) -> str:
        if vtype.shape:
            return "image[" + "x".join(str(s) for s in vtype.shape) + "]"
        return "image"

    def literal(self, vtype: ValueType, data: Any) -> Any:
        raise ValueError("an image has no literal form")

    def default(self, vtype: ValueType) -> Any:
        return np.zeros(vtype.shape, dtype=np.uint8) if vtype.shape else None

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if not isinstance(value, np.ndarray) or value.dtype != np.uint8 or value.ndim != 3:
            return "expected a uint8 (H, W, 3) numpy array"
        if vtype.shape and tuple(value.shape) != tuple(vtype.shape):
            return f"expected shape {vtype.shape}, got {value.shape}"
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        if not vtype.shape:
            return None
        image_shape = tuple(vtype.shape)

        def check(v: Any) -> Any:
            if type(v) is _ndarray and v.dtype is _U8 and v.shape == image_shape:
                return v
            return refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, np.ndarray) and _is_image(value)

    def to_json(self, value: Any) -> Any:
        return {"image": list(value.shape), "sha1": hashlib.sha1(value.tobytes()).hexdigest()}

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        raise ValueError("a trace holds an image's shape and digest, not its pixels")

    def copy(self, value: Any) -> Any:
        return value.copy()


TWIST_PARTS = ("vx", "vy", "vz", "wx", "wy", "wz")
"""A twist's components: linear velocity (m/s), then angular velocity (rad/s)."""


def twist_from_yaml(data: Any) -> pin.Motion:
    """A twist written as {v: [x, y, z], w: [x, y, z]} (m/s, rad/s; a part left out is zero)."""
    if not isinstance(data, dict):
        raise ValueError("a twist is a mapping {v: [x, y, z], w: [x, y, z]} (m/s, rad/s)")
    extra = set(data) - {"v", "w"}
    if extra:
        raise ValueError(f"unknown twist key '{sorted(extra)[0]}'; allowed: v (m/s), w (rad/s)")
    return pin.Motion(_floats(data.get("v", [0.0, 0.0, 0.0]), 3, "v"),
                      _floats(data.get("w", [0.0, 0.0, 0.0]), 3, "w"))


class TwistKind(Kind):
    """A spatial velocity: linear velocity v in m/s and angular velocity w in rad/s, both in
    the same frame (Pinocchio's `Motion`). Its units are the type's, not the field's."""

    exact_types = (pin.Motion,)
    name = "twist"
    representation = "pinocchio.Motion (finite): linear v in m/s, angular w in rad/s"
    fixed_unit = "m/s, rad/s"
    plottable = True

    def details_problem(self, vtype: ValueType) -> str | None:
        if vtype.unit is not None:
            return "a twist's units are fixed (v in m/s, w in rad/s): give it no 'unit'"
        return None

    def literal(self, vtype: ValueType, data: Any) -> Any:
        return twist_from_yaml(data)

    def default(self, vtype: ValueType) -> Any:
        return pin.Motion.Zero()

    def conforms(self, vtype: ValueType, value: Any) -> str | None:
        if not isinstance(value, pin.Motion):
            return f"expected pinocchio.Motion, got {type(value).__name__}"
        for part in ("linear", "angular"):
            if not np.all(np.isfinite(getattr(value, part))):
                return f"expected a finite twist, its {part} part has " + _first_bad(
                    getattr(value, part)
                )
        return None

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        def check(v: Any) -> Any:
            if type(v) is _Motion and _isfinite(sum(v.vector.tolist())):
                return v
            return refuse(v)

        return check

    def owns(self, value: Any) -> bool:
        return isinstance(value, pin.Motion)

    def to_json(self, value: Any) -> Any:
        return {"v": [_number_json(float(x)) for x in value.linear],
                "w": [_number_json(float(x)) for x in value.angular]}

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        if not isinstance(data, dict) or set(data) != {"v", "w"}:
            raise ValueError("a traced twist is {v, w}")
        return pin.Motion(_traced_floats(data["v"], 3), _traced_floats(data["w"], 3))

    def json_owns(self, data: Any) -> bool:
        return isinstance(data, dict) and set(data) == {"v", "w"}

    def copy(self, value: Any) -> Any:
        return pin.Motion(value)

    def text(self, value: Any) -> str:
        v = ", ".join(_number_text(float(x)) for x in value.linear)
        w = ", ".join(_number_text(float(x)) for x in value.angular)
        return f"v [{v}] m/s, w [{w}] rad/s"

    def latex(self, value: Any, written: str) -> str:
        v = ", ".join(_number_text(float(x)) for x in value.linear)
        w = ", ".join(_number_text(float(x)) for x in value.angular)
        return f"(v = ({v})\\,\\mathrm{{m/s}},\\ \\omega = ({w})\\,\\mathrm{{rad/s}})"

    def components(self, size: int | None) -> tuple[str, ...]:
        return TWIST_PARTS

    def columns(self, data: list[Any]) -> tuple[str, ...]:
        return TWIST_PARTS

    def numbers(self, data: Any, width: int) -> list[float]:
        row: list[float] = []
        for part in ("v", "w"):
            given = data.get(part) if isinstance(data, dict) else None
            numbers = [to_number(x) for x in given] if isinstance(given, list) else []
            row += (numbers + [math.nan] * 3)[:3]
        return row

    def plot_groups(self, columns: tuple[str, ...]) -> tuple[PlotGroup, ...]:
        return (PlotGroup(TWIST_PARTS[:3], "m/s", "linear", entity="linear"),
                PlotGroup(TWIST_PARTS[3:], "rad/s", "angular", entity="angular"))


class AnyKind(Kind):
    """What a block port may leave open: any value, passed as it is."""

    name = "any"
    representation = "any Python value"
    field = False

    def literal(self, vtype: ValueType, data: Any) -> Any:
        return data

    def write_check(self, vtype: ValueType, refuse: Checker) -> Checker | None:
        return _same

    def from_json(self, vtype: ValueType, data: Any) -> Any:
        return data


def _same(value: Any) -> Any:
    return value


REGISTRY: Mapping[str, Kind] = MappingProxyType({
    k.name: k
    for k in (
        FloatKind(),
        IntKind(),
        BoolKind(),
        EnumKind(),
        PoseKind(),
        VectorKind(),
        ImageKind(),
        TwistKind(),
        AnyKind(),
    )
})
"""Every value type, by name, in the order the documentation lists them."""

KINDS = tuple(REGISTRY)
FIELD_KINDS = tuple(name for name, k in REGISTRY.items() if k.field)
"""The types a field may declare (`type:` in the spec)."""
JSON_KINDS = tuple(k for k in REGISTRY.values() if k.field)
_BY_TYPE: Mapping[type, Kind] = MappingProxyType(
    {t: k for k in JSON_KINDS for t in k.exact_types}
)


def kind_of(vtype: ValueType | str) -> Kind:
    """The Kind of a declared type (or of a kind's name); KeyError for an unknown one."""
    return REGISTRY[vtype if isinstance(vtype, str) else vtype.kind]


def field_details_problem(
    kind: str, size: int | None, values: list[str] | None, shape: list[int] | None,
    has_init: bool, unit: str | None,
) -> str | None:
    """What is wrong with a field's details for its type (the spec model's check), or None."""
    k = REGISTRY[kind]
    if k.sized and size is None:
        return f"a {kind} field needs 'size'"
    if not k.sized and size is not None:
        return f"'size' is for {_names(lambda x: x.sized)} fields only"
    if k.has_values:
        if not values:
            return f"an {kind} field needs 'values', e.g. [FREE, BUSY]"
        if len(set(values)) != len(values):
            return f"{kind} values must be distinct"
    elif values is not None:
        return f"'values' is for {_names(lambda x: x.has_values)} fields only"
    if shape is not None and (not k.has_shape or len(shape) != 3 or shape[2] != 3):
        return f"'shape' is for {_names(lambda x: x.has_shape)} fields only, as [height, width, 3]"
    if not k.has_literal and has_init:
        return f"an {kind} field has no initial value"
    return k.details_problem(ValueType(kind, unit=unit))


def _names(which: Callable[[Kind], bool]) -> str:
    return " or ".join(k.name for k in REGISTRY.values() if which(k))


_SHORT = re.compile(r"^(" + "|".join(KINDS) + r")(?:\[(\d+)\])?$")


def parse_block_type(text: str) -> ValueType:
    """Parse the short type strings blocks declare: 'pose', 'float', 'vector[6]', 'enum', …"""
    match = _SHORT.match(text.strip())
    if not match:
        raise ValueError(f"unknown block port type {text!r}; use one of {', '.join(KINDS)}")
    kind, size = match.group(1), match.group(2)
    return ValueType(kind, size=int(size) if size else None)


def accepts(port: ValueType, value: ValueType) -> bool:
    """Whether a value of type `value` may be passed where `port` is declared.

    A block port's type may leave details open ('vector' for any size, 'enum' for any enum,
    'any' for anything); declared fields are exact, units included when both sides name one.
    """
    if port.kind == "any" or value.kind == "any":
        return True
    if port.kind != value.kind:
        return value.kind in kind_of(port).accepts_kinds
    if not kind_of(port).fits(port, value):
        return False
    if port.unit and value.unit and port.unit != value.unit:
        return False
    return True


def literal(vtype: ValueType, data: Any) -> Any:
    """Read a YAML literal as a run-time value of `vtype`; ValueError with a short reason."""
    return kind_of(vtype).literal(vtype, data)


def default(vtype: ValueType) -> Any:
    """The type's zero (None for a type without one, or for an image of no shape)."""
    return kind_of(vtype).default(vtype)


def initial(vtype: ValueType) -> Any:
    """A memory field's value when the spec gives no `init`: the default, or None for a
    type without literals (an image has no initial value)."""
    k = kind_of(vtype)
    return k.default(vtype) if k.has_literal else None


def conforms(vtype: ValueType, value: Any) -> str | None:
    """None when a run-time value fits the type, else a short description of the mismatch.

    Fitting means the run-time representation of the module docstring, and for enums a
    declared value; a float, every element of a vector and a pose's translation and
    rotation must also be finite, since a NaN or an infinity is never a measurement or a
    command, and passed on it would poison every value computed from it.
    """
    return kind_of(vtype).conforms(vtype, value)


def write_check(vtype: ValueType, refuse: Checker) -> Checker:
    """The check of every value written to a field of `vtype`: the type's fast path, which
    hands what it does not accept to `refuse`, or `refuse` alone."""
    return kind_of(vtype).write_check(vtype, refuse) or refuse


def owner(value: Any) -> Kind | None:
    """The type whose representation a run-time value is, or None."""
    exact = _BY_TYPE.get(type(value))
    if exact is not None:
        return exact
    for k in JSON_KINDS:
        if k.owns(value):
            return k
    return None


def text(vtype: ValueType, value: Any) -> str:
    """A run-time value of `vtype` as the spec would write it ('—' for none)."""
    return "—" if value is None else kind_of(vtype).text(value)


def unit_text(vtype: ValueType) -> str | None:
    """The unit a table shows: the field's, or the one its type fixes."""
    return kind_of(vtype).unit_text(vtype)


def without_unit(vtype: ValueType) -> str:
    return str(dataclasses.replace(vtype, unit=None))
