"""Blocks of specs/examples/counter.yaml: a fast ticker and a slower controller that reads it."""

from __future__ import annotations

from redcube.blocks import transition_block


@transition_block(reads={"value": "int"}, writes={"next": "int"}, latex=r"n' = n + 1")
def increment(value: int) -> dict[str, int]:
    """The value plus one."""
    return {"next": value + 1}


@transition_block(reads={"value": "int", "limit": "int"}, writes={"reached": "bool"},
                  latex=r"reached = (value \geq limit)")
def at_least(value: int, limit: int) -> dict[str, bool]:
    """Whether the value has reached the limit."""
    return {"reached": value >= limit}


@transition_block(reads={"flag": "bool"}, writes={"choice": "enum"}, params=("if_true", "if_false"))
def choose(flag: bool, if_true: str, if_false: str) -> dict[str, str]:
    """One of two enum values, by a flag."""
    return {"choice": if_true if flag else if_false}
