"""Blocks the bad specs bind (a Python file beside a spec may hold blocks)."""

from __future__ import annotations

from redcube.blocks import transition_block


@transition_block(reads={"x": "float"}, writes={"y": "float"}, params=("gain",))
def scale(x: float, gain: float = 1.0) -> dict[str, float]:
    """y = gain * x."""
    return {"y": gain * x}


@transition_block(reads={"x": "float"}, writes={"y": "float"}, params=("k",))
def needs_k(x: float, k: float) -> dict[str, float]:
    """A block whose parameter has no default."""
    return {"y": k * x}
