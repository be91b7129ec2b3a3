"""Value types of the spec language: how a literal is read from YAML, how a run-time value is
checked, and whether one type may flow into another.

Run-time representations: float → float, int → int, bool → bool, enum → str (one of the
declared values), pose → pinocchio.SE3, vector → numpy float array of the declared size,
image → numpy uint8 array (H, W, 3).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

KINDS = ("float", "int", "bool", "enum", "pose", "vector", "image", "any")


@dataclass(frozen=True)
class ValueType:
    """A declared type: kind plus the details that kind needs (unit, size, values, shape)."""

    kind: str
    unit: str | None = None
    size: int | None = None  # vector length
    values: tuple[str, ...] = ()  # enum values
    shape: tuple[int, ...] | None = None  # image shape

    def __str__(self) -> str:
        if self.kind == "vector":
            text = f"vector[{self.size}]" if self.size else "vector"
        elif self.kind == "enum":
            text = "enum{" + ", ".join(self.values) + "}" if self.values else "enum"
        elif self.kind == "image" and self.shape:
            text = "image[" + "x".join(str(s) for s in self.shape) + "]"
        else:
            text = self.kind
        return f"{text} [{self.unit}]" if self.unit else text

    @property
    def is_finite(self) -> bool:
        """Whether the type has a finite domain the checker can enumerate."""
        return self.kind in ("bool", "enum")

    @property
    def is_numeric(self) -> bool:
        return self.kind in ("float", "int")


_SHORT = re.compile(r"^(float|int|bool|pose|image|any|enum|vector)(?:\[(\d+)\])?$")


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
        return port.kind == "float" and value.kind == "int"
    if port.kind == "vector" and port.size and value.size and port.size != value.size:
        return False
    if (
        port.kind == "enum"
        and port.values
        and value.values
        and set(value.values) - set(port.values)
    ):
        return False
    if port.unit and value.unit and port.unit != value.unit:
        return False
    return True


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


def _floats(data: Any, n: int, what: str) -> np.ndarray:
    if not isinstance(data, list) or len(data) != n:
        raise ValueError(f"{what} must be a list of {n} numbers")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data):
        raise ValueError(f"{what} must be a list of {n} numbers")
    arr = np.array(data, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite")
    return arr


def literal(vtype: ValueType, data: Any) -> Any:
    """Read a YAML literal as a run-time value of `vtype`; ValueError with a short reason."""
    kind = vtype.kind
    if kind == "float":
        if isinstance(data, bool) or not isinstance(data, (int, float)) or not math.isfinite(data):
            raise ValueError(f"expected a finite number, got {data!r}")
        return float(data)
    if kind == "int":
        if isinstance(data, bool) or not isinstance(data, int):
            raise ValueError(f"expected an integer, got {data!r}")
        return int(data)
    if kind == "bool":
        if not isinstance(data, bool):
            raise ValueError(f"expected true or false, got {data!r}")
        return data
    if kind == "enum":
        if data not in vtype.values:
            raise ValueError(f"expected one of {', '.join(vtype.values)}, got {data!r}")
        return str(data)
    if kind == "pose":
        return pose_from_yaml(data)
    if kind == "vector":
        arr = _floats(data, vtype.size or len(data) if isinstance(data, list) else -1, "vector")
        return arr
    if kind == "image":
        raise ValueError("an image has no literal form")
    return data


def conforms(vtype: ValueType, value: Any) -> str | None:
    """None when a run-time value fits the type, else a short description of the mismatch.

    Fitting means the run-time representation of the module docstring, and for enums a
    declared value; a float, every element of a vector and a pose's translation and
    rotation must also be finite, since a NaN or an infinity is never a measurement or a
    command, and passed on it would poison every value computed from it.
    """
    kind = vtype.kind
    if kind == "any":
        return None
    check = _CONFORMS.get(kind)
    return None if check is None else check(vtype, value)


def _float_conforms(vtype: ValueType, value: Any) -> str | None:
    if isinstance(value, bool) or not isinstance(value, (float, int, np.floating, np.integer)):
        return f"expected float, got {type(value).__name__}"
    if isinstance(value, (float, np.floating)) and not np.isfinite(value):
        return f"expected a finite float, got {float(value)!r}"
    return None


def _int_conforms(vtype: ValueType, value: Any) -> str | None:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        return f"expected int, got {type(value).__name__}" + (
            f" {float(value)!r}" if isinstance(value, (float, np.floating)) else ""
        )
    return None


def _bool_conforms(vtype: ValueType, value: Any) -> str | None:
    if isinstance(value, (bool, np.bool_)):
        return None
    return f"expected bool, got {type(value).__name__}"


def _enum_conforms(vtype: ValueType, value: Any) -> str | None:
    if not isinstance(value, str):
        return f"expected an enum value (str), got {type(value).__name__}"
    if vtype.values and value not in vtype.values:
        return f"expected one of {', '.join(vtype.values)}, got {value!r}"
    return None


def _pose_conforms(vtype: ValueType, value: Any) -> str | None:
    if not isinstance(value, pin.SE3):
        return f"expected pinocchio.SE3, got {type(value).__name__}"
    for part in ("translation", "rotation"):
        if not np.all(np.isfinite(getattr(value, part))):
            return f"expected a finite pose, its {part} has {_first_bad(getattr(value, part))}"
    return None


def _vector_conforms(vtype: ValueType, value: Any) -> str | None:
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


def _image_conforms(vtype: ValueType, value: Any) -> str | None:
    if not isinstance(value, np.ndarray) or value.dtype != np.uint8 or value.ndim != 3:
        return "expected a uint8 (H, W, 3) numpy array"
    if vtype.shape and tuple(value.shape) != tuple(vtype.shape):
        return f"expected shape {vtype.shape}, got {value.shape}"
    return None


def _first_bad(array: np.ndarray) -> str:
    """'nan at [2]': the first element that is not finite, and where."""
    index = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
    return f"{float(array[index])!r} at [{', '.join(map(str, index))}]"


_CONFORMS = {
    "float": _float_conforms,
    "int": _int_conforms,
    "bool": _bool_conforms,
    "enum": _enum_conforms,
    "pose": _pose_conforms,
    "vector": _vector_conforms,
    "image": _image_conforms,
}
