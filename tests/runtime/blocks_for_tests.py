"""Small real blocks the runtime tests bind (as a file beside the generated specs)."""

from __future__ import annotations

from redcube.blocks import transition_block


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def increment(value: int) -> dict[str, int]:
    return {"next": value + 1}


@transition_block(reads={"value": "int"}, writes={"choice": "enum"}, params=("values",))
def pick_by_value(value: int, values: list) -> dict[str, str]:
    """values[value mod len(values)]: a deterministic but varied enum choice."""
    return {"choice": values[value % len(values)]}


@transition_block(reads={"value": "int"}, writes={"wrong": "int"})
def breaks_contract(value: int) -> dict[str, int]:
    return {"not_declared": value}


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def returns_float(value: int) -> dict[str, float]:
    return {"next": value + 0.5}
