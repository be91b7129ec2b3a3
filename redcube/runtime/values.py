"""Run-time values as JSON (for traces and reports), and digests of images."""

from __future__ import annotations

import hashlib
import math
from typing import Any

import numpy as np
import pinocchio as pin


def to_json(value: Any) -> Any:
    """A JSON-ready form of a run-time value; images become shape plus a SHA-1 digest."""
    if isinstance(value, pin.SE3):
        q = pin.Quaternion(value.rotation).coeffs()  # x, y, z, w
        return {"xyz": [round(float(v), 9) for v in value.translation],
                "quat": [round(float(v), 9) for v in q]}
    if isinstance(value, np.ndarray):
        if value.dtype == np.uint8 and value.ndim == 3:
            return {"image": list(value.shape), "sha1": hashlib.sha1(value.tobytes()).hexdigest()}
        return [round(x, 9) if math.isfinite(x) else str(x) for x in map(float, value.ravel())]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        return round(number, 9) if math.isfinite(number) else str(number)  # JSON has no NaN
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    if value is None or isinstance(value, str):
        return value
    return repr(value)  # whatever else a block put through an `any` port: shown, not lost


def copy_value(value: Any) -> Any:
    """An independent copy of a mutable value (poses, arrays), so a peer cannot alias it."""
    if isinstance(value, pin.SE3):
        return pin.SE3(value)
    if isinstance(value, np.ndarray):
        return value.copy()
    return value
