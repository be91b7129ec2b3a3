"""`redcube trace plot`: fields of a trace over simulated time, above the behaviours.

One panel per field (or per group of fields drawn together), sharing the time axis: a
number as a step curve (a value holds until it is written again), a vector one curve per
component, a pose its position (x, y, z) and, in a panel of its own, its yaw; an enum or a
boolean a step curve over its values. Behind each panel's curves, lightly, the behaviour
its subsystem was in; under all the panels one band per subsystem, coloured by behaviour.

Drawn with matplotlib's object API (no pyplot, no global state, no display needed).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from redcube.runtime.trace import TraceSummary
from redcube.view.palette import BEHAVIOUR_COLOURS
from redcube.view.series import Panel, Series

FORMATS = ("png", "svg", "pdf")
LINE_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
WIDTH_IN, PANEL_IN, BAND_IN = 11.0, 1.9, 0.42
LABEL_EM = 0.0065
"""About the share of the time axis one character of a band's label takes."""
SPARSE = 60
"""A series of at most this many samples gets a marker at each."""
SHADE_MIN = 0.004
"""Spans shorter than this share of the run are not shaded behind the curves."""
DPI = 110


def behaviour_colours(summary: TraceSummary) -> dict[str, dict[str, str]]:
    """sub -> behaviour -> colour, fixed by the order of the behaviours."""
    return {
        sub: {
            name: BEHAVIOUR_COLOURS[i % len(BEHAVIOUR_COLOURS)]
            for i, name in enumerate(summary.behaviours.get(sub, {}))
        }
        for sub in summary.timelines
    }


def figure(summary: TraceSummary, panels: Sequence[tuple[Panel, list[Series]]]) -> Any:
    """The figure: the panels, then the behaviour bands of every subsystem that stepped."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rows = [s for s in sorted(summary.timelines) if summary.timelines[s]]
    axes_panels = [(panel, group) for panel, series in panels for group in _split(series)]
    heights = [_height(group) for _, group in axes_panels] + [BAND_IN * max(1, len(rows)) + 0.25]
    fig = Figure(figsize=(WIDTH_IN, sum(heights) + 0.9), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(heights), 1, sharex=True, height_ratios=heights, squeeze=False)[:, 0]
    colours = behaviour_colours(summary)
    end_s = max(summary.last_ms / 1000.0, 1e-3)
    for ax, (panel, group) in zip(axes, axes_panels, strict=False):
        _shade(ax, summary, group[0].ref.sub, colours)
        _draw(ax, panel, group, end_s)
    _bands(axes[-1], summary, rows, colours)
    axes[-1].set_xlim(0.0, end_s)
    axes[-1].set_xlabel("simulated time (s)")
    header, end = summary.header, summary.end
    name = Path(str(header.get("spec", "trace"))).name
    fig.suptitle(
        f"{name}: seed {header.get('seed')}, {end_s:.3f} s simulated, "
        + (f"ended by {end.get('reason')}" if end else "cut short"),
        fontsize=11,
    )
    return fig


def _height(group: list[Series]) -> float:
    levels = group[0].levels
    return PANEL_IN if levels is None else min(PANEL_IN, 0.55 + 0.28 * len(levels))


def _split(series: list[Series]) -> list[list[Series]]:
    """Series that share axes: same unit and not enums; enums and degrees apart."""
    groups: list[list[Series]] = []
    for s in series:
        for group in groups:
            g = group[0]
            if g.levels is None and s.levels is None and g.unit == s.unit:
                group.append(s)
                break
        else:
            groups.append([s])
    return groups


def _draw(ax: Any, panel: Panel, group: list[Series], end_s: float) -> None:
    lines = 0
    several = len(group) > 1 or len(group[0].labels) > 1
    for s in group:
        t, values = s.t_s, s.values
        if len(t) and t[-1] < end_s:  # a value holds until it is written again
            t, values = np.append(t, end_s), np.vstack([values, values[-1:]])
        sparse = len(s.t_s) <= SPARSE
        for j, label in enumerate(s.labels):
            name = f"{s.ref.name}{'.' + label if label else ''}" if len(group) > 1 else label
            colour = LINE_COLOURS[lines % len(LINE_COLOURS)]
            ax.plot(
                t,
                values[:, j],
                drawstyle="steps-post",
                color=colour,
                linewidth=1.4,
                label=name or str(s.ref),
            )
            if sparse:  # few writes: show when they came
                ax.plot(s.t_s, s.values[:, j], "o", color=colour, markersize=3.5)
            lines += 1
    first = group[0]
    if first.levels is not None:
        ax.set_yticks(range(len(first.levels)), first.levels)
        ax.set_ylim(-0.5, len(first.levels) - 0.5)
    ax.set_title(_title(panel, group), fontsize=9, loc="left")
    if first.unit:
        ax.set_ylabel(first.unit, fontsize=9)
    ax.grid(True, axis="y", color="#e6e6e6", linewidth=0.8)
    ax.tick_params(labelsize=8)
    if several:
        ax.legend(fontsize=8, loc="upper right", ncol=min(4, lines), framealpha=0.85)


def _title(panel: Panel, group: list[Series]) -> str:
    """'tip height (c1.x_e.T_0E_c.z)', 'c1.memory.track_p', 'e1_1.y_c.T_0E_c yaw'."""
    refs = ", ".join(str(s.ref) for s in group)
    title = f"{panel.title} ({refs})" if panel.title else refs
    return title + (f" {group[0].part}" if group[0].part else "")


def _shade(ax: Any, summary: TraceSummary, sub: str, colours: dict[str, dict[str, str]]) -> None:
    """The subsystem's behaviours behind the curves; spans too short to see are left out
    (a subsystem switching every step would stripe the panel)."""
    shortest = SHADE_MIN * summary.last_ms
    spans = [s for s in summary.timelines.get(sub, []) if s.duration_ms >= shortest]
    if len(spans) < 2:
        return  # one behaviour all along: nothing to tell apart
    for span in spans:
        colour = colours.get(sub, {}).get(span.behaviour, "#ffffff")
        ax.axvspan(span.start_ms / 1000, span.end_ms / 1000, color=colour, alpha=0.28, lw=0)


def _bands(
    ax: Any, summary: TraceSummary, rows: list[str], colours: dict[str, dict[str, str]]
) -> None:
    """One band per subsystem, a coloured bar per span, named where there is room."""
    end_s = max(summary.last_ms / 1000.0, 1e-3)
    handles: list[Any] = []
    from matplotlib.patches import Patch

    for i, sub in enumerate(rows):
        y = len(rows) - 1 - i
        spans = summary.timelines[sub]
        ax.broken_barh(
            [(s.start_ms / 1000, s.duration_ms / 1000) for s in spans],
            (y - 0.4, 0.8),
            facecolors=[colours[sub].get(s.behaviour, "#ffffff") for s in spans],
            linewidth=0,
        )
        for s in spans:
            if s.duration_ms / 1000 > end_s * LABEL_EM * (len(s.behaviour) + 2):
                ax.text(
                    (s.start_ms + s.end_ms) / 2000,
                    y,
                    s.behaviour,
                    ha="center",
                    va="center",
                    fontsize=7.5,
                    clip_on=True,
                )
        handles += [Patch(facecolor=c, label=f"{sub}: {b}") for b, c in colours[sub].items()]
    ax.set_yticks(range(len(rows)), list(reversed(rows)))
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.tick_params(labelsize=8)
    ax.set_title("behaviours", fontsize=9, loc="left")
    for side in ("top", "right", "left"):
        ax.spines[side].set_visible(False)
    ax.legend(
        handles=handles,
        fontsize=7.5,
        loc="upper left",
        bbox_to_anchor=(0.0, -0.55),
        ncol=min(6, max(1, len(handles))),
        frameon=False,
    )


def save(fig: Any, path: Path) -> None:
    """Write the figure; the format is the file's suffix (PNG, SVG or PDF)."""
    fmt = path.suffix.lower().lstrip(".")
    options: dict[str, Any] = {"dpi": DPI} if fmt == "png" else {"metadata": {"Date": None}}
    if fmt == "pdf":
        options = {"metadata": {"CreationDate": None}}
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, **options)
    path.write_bytes(buf.getvalue())
