"""The colours every view of a run gives a subsystem's behaviours — the plots, the Rerun
recording and the video — so a behaviour looks the same wherever it is shown."""

from __future__ import annotations

BEHAVIOUR_COLOURS = (
    "#d9d9d9",
    "#fdb462",
    "#80b1d3",
    "#b3de69",
    "#fb8072",
    "#bebada",
    "#8dd3c7",
    "#fccde5",
    "#ffed6f",
    "#bc80bd",
)
"""A subsystem's behaviours in the order the spec declares them; the first (most often the
one that waits) is grey."""


def behaviour_rgb(index: int) -> tuple[int, int, int]:
    """The colour of a subsystem's `index`-th behaviour, as 0..255 RGB."""
    h = BEHAVIOUR_COLOURS[index % len(BEHAVIOUR_COLOURS)].lstrip("#")
    return (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16))
