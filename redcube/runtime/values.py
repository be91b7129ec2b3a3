"""Run-time values as JSON (for traces and reports), and copies; each type's own form is the
registry's (`redcube.spec.types`), containers and other values are handled here."""

from __future__ import annotations

from typing import Any

from redcube.spec.types import owner


def to_json(value: Any) -> Any:
    """A JSON-ready form of a run-time value; images become shape plus a SHA-1 digest."""
    kind = owner(value)
    if kind is not None:
        return kind.to_json(value)
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    if value is None:
        return value
    return repr(value)  # whatever else a block put through an `any` port: shown, not lost


def copy_value(value: Any) -> Any:
    """An independent copy of a mutable value (poses, arrays), so a peer cannot alias it."""
    kind = owner(value)
    return value if kind is None else kind.copy(value)
