"""Tiny transition blocks for the test specs (bindings to a file beside the spec are allowed)."""

from __future__ import annotations

import numpy as np

from redcube.blocks import transition_block


@transition_block(reads={"x": "float", "target": "float"}, writes={"u": "float"}, params=("gain",))
def step_towards(x: float, target: float, gain: float = 1.0) -> dict[str, float]:
    """Move a share of the way to the target."""
    return {"u": x + gain * (target - x)}


@transition_block(reads={"x": "float", "target": "float"}, writes={"mode": "enum"})
def arrived(x: float, target: float) -> dict[str, str]:
    """BUSY once within a millimetre of the target."""
    return {"mode": "BUSY" if abs(target - x) < 1e-3 else "FREE"}


@transition_block(reads={"image": "image"}, writes={"found": "bool", "x": "float"})
def find(image: np.ndarray) -> dict[str, object]:
    """Whether anything bright is in the image, and where (its column)."""
    bright = np.argwhere(image.sum(axis=2) > 0)
    return {"found": bool(len(bright)), "x": float(bright[0][1]) if len(bright) else 0.0}
