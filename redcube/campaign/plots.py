"""The campaign's plots, as PNG and SVG under DIR/plots/.

For the conveyor cell: the red cubes binned per variant with their 95 % intervals; each
red cube's outcome against the belt speed when it was spawned; the grasp error; the pick
cycle (spawn to grasp, grasp to release). For every spec: each subsystem's p99 compute
time per step against its period. For another plant: its numeric figures per variant.

Drawn with matplotlib's object API (no pyplot, no global state, no display needed).
"""

from __future__ import annotations

import io
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from redcube.campaign.backends import CampaignError
from redcube.campaign.store import write_atomic
from redcube.campaign.summary import Group, groups, is_cell, plant_figures, wilson

MATPLOTLIB_MISSING = "the plots need matplotlib, which is not installed: pip install matplotlib"
OUTCOMES = ("binned", "held", "dropped", "missed", "on_belt")
"""A cube's outcomes in the conveyor cell's report (held: still in the hand at the end)."""
OUTCOME_COLOURS = {
    "binned": "#2a9d3f",
    "held": "#3b6fb6",
    "dropped": "#e08a1e",
    "missed": "#c8322b",
    "on_belt": "#7f7f7f",
}
SIZE = (8.0, 4.8)
DPI = 110


def _figure(size: tuple[float, float] = SIZE, rows: int = 1, cols: int = 1, **kw: Any):
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise CampaignError(MATPLOTLIB_MISSING) from None
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False, **kw)
    return fig, axes


def _save(fig: Any, folder: Path, name: str) -> list[Path]:
    paths = []
    for ext, options in (("png", {"dpi": DPI}), ("svg", {"metadata": {"Date": None}})):
        buf = io.BytesIO()
        fig.savefig(buf, format=ext, **options)
        path = folder / f"{name}.{ext}"
        write_atomic(path, buf.getvalue())
        paths.append(path)
    return paths


def _label(g: Group, many_scenarios: bool) -> str:
    return f"{g.scenario} · {g.variant}" if many_scenarios else g.variant


def _colours(n: int) -> list[Any]:
    from matplotlib import colormaps

    cmap = colormaps["tab10"]
    return [cmap(i % 10) for i in range(n)]


def binned_rate(gs: Sequence[Group], folder: Path) -> list[Path]:
    scenarios = list(dict.fromkeys(g.scenario for g in gs))
    variants = list(dict.fromkeys(g.variant for g in gs))
    fig, ax = _figure((max(7.5, 1.3 * len(variants) + 3), 4.8))
    ax = ax[0][0]
    width = 0.7 / max(1, len(scenarios))
    for si, (scenario, colour) in enumerate(zip(scenarios, _colours(len(scenarios)), strict=True)):
        xs, ys, lows, highs, notes = [], [], [], [], []
        for vi, variant in enumerate(variants):
            g = next((g for g in gs if g.scenario == scenario and g.variant == variant), None)
            if g is None:
                continue
            k, n, rate, lo, hi = g.binned()
            if not n:
                continue
            xs.append(vi + (si - (len(scenarios) - 1) / 2) * width)
            ys.append(100 * rate)
            lows.append(100 * (rate - lo))
            highs.append(100 * (hi - rate))
            notes.append(f"{k}/{n}")
        ax.errorbar(
            xs, ys, yerr=[lows, highs], fmt="o", ms=7, capsize=5, color=colour, label=scenario
        )
        for x, y, h, note in zip(xs, ys, highs, notes, strict=True):
            ax.annotate(
                note,
                (x, min(y + h, 100)),
                textcoords="offset points",
                xytext=(0, 6),
                ha="center",
                fontsize=8,
                color=colour,
            )
    ax.set_xticks(
        range(len(variants)),
        variants,
        rotation=20 if len(variants) > 3 else 0,
        ha="right" if len(variants) > 3 else "center",
    )
    ax.set_xlim(-0.6, len(variants) - 0.4)
    ax.set_ylim(min(0.0, ax.get_ylim()[0]), 108)
    ax.set_ylabel("red cubes binned (%)")
    ax.set_xlabel("variant")
    ax.set_title("Red cubes binned per variant (95 % confidence intervals)")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(title="scenario", loc="lower right", fontsize=8)
    return _save(fig, folder, "binned_rate")


def _target_cubes(g: Group) -> list[dict[str, Any]]:
    return [c for r in g.ok for c in (r.get("plant") or {}).get("cubes") or [] if c.get("target")]


def outcome_vs_speed(gs: Sequence[Group], folder: Path, many: bool) -> list[Path]:
    cubes = [(g, c) for g in gs for c in _target_cubes(g) if c.get("belt_speed_mps") is not None]
    if not cubes:
        return []
    fig, axes = _figure((8.0, 6.4), 2, 1, sharex=True)
    top, bottom = axes[0][0], axes[1][0]
    found = {str(c.get("outcome")) for _, c in cubes}
    seen = [o for o in OUTCOMES if o in found] + sorted(found - set(OUTCOMES))
    for i, outcome in enumerate(seen):
        xs = [float(c["belt_speed_mps"]) for _, c in cubes if c.get("outcome") == outcome]
        ys = [i + 0.15 * math.sin(7.3 * j) for j in range(len(xs))]  # a fixed spread, no RNG
        colour = OUTCOME_COLOURS.get(outcome, "#444444")
        top.scatter(xs, ys, s=16, alpha=0.7, color=colour, label=f"{outcome} ({len(xs)})")
    top.set_yticks(range(len(seen)), seen)
    top.set_ylim(-0.6, len(seen) - 0.4)
    for i in range(1, len(seen)):
        top.axhline(i - 0.5, color="#dddddd", linewidth=0.8)
    top.set_ylabel("outcome")
    top.set_title("Each red cube's outcome against the belt speed at its spawn")
    top.legend(fontsize=8, loc="upper right")
    top.grid(axis="x", alpha=0.3)
    speeds = [float(c["belt_speed_mps"]) for _, c in cubes]
    lo, hi = min(speeds), max(speeds)
    edges = [lo + (hi - lo) * i / 5 for i in range(6)] if hi > lo else [lo - 0.005, lo + 0.005]
    for g, colour in zip(gs, _colours(len(gs)), strict=True):
        mine = [c for gg, c in cubes if gg is g]
        xs, ys, err_lo, err_hi = [], [], [], []
        for a, b in zip(edges, edges[1:], strict=False):
            inside = [c for c in mine if a <= float(c["belt_speed_mps"]) <= b]
            if not inside:
                continue
            k = sum(c.get("outcome") == "binned" for c in inside)
            rate = k / len(inside)
            w_lo, w_hi = wilson(k, len(inside))
            xs.append((a + b) / 2)
            ys.append(100 * rate)
            err_lo.append(100 * (rate - w_lo))
            err_hi.append(100 * (w_hi - rate))
        if xs:
            bottom.errorbar(
                xs,
                ys,
                yerr=[err_lo, err_hi],
                fmt="o-",
                capsize=4,
                color=colour,
                label=_label(g, many),
            )
    bottom.set_ylim(-5, 108)
    bottom.set_xlabel("belt speed at the cube's spawn (m/s)")
    bottom.set_ylabel("binned (%), 95 % CI")
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize=8, loc="lower left")
    return _save(fig, folder, "outcome_vs_belt_speed")


def grasp_error(gs: Sequence[Group], folder: Path, many: bool) -> list[Path]:
    data = [(g, g.grasp_errors()) for g in gs]
    data = [(g, e) for g, e in data if e]
    if not data:
        return []
    fig, ax = _figure()
    ax = ax[0][0]
    top = max(max(e) for _, e in data)
    bins = [top * i / 30 for i in range(31)] if top > 0 else 10
    for (g, errors), colour in zip(data, _colours(len(data)), strict=True):
        med = statistics.median(errors)
        ax.hist(
            errors,
            bins=bins,
            histtype="step",
            linewidth=1.8,
            color=colour,
            label=f"{_label(g, many)}: n = {len(errors)}, median {med:.2f} mm",
        )
        ax.axvline(med, color=colour, linestyle="--", linewidth=1)
    ax.set_xlabel("grasp error: gripper centre to cube centre when the fingers closed (mm)")
    ax.set_ylabel("red cubes grasped")
    ax.yaxis.set_major_locator(_integers())
    ax.set_title("Grasp error (dashed: the median)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, folder, "grasp_error")


def pick_cycle(gs: Sequence[Group], folder: Path, many: bool) -> list[Path]:
    phases = []
    for g in gs:
        binned = [
            c
            for c in _target_cubes(g)
            if c.get("outcome") == "binned"
            and c.get("t_grasp_s") is not None
            and c.get("t_release_s") is not None
        ]
        ride = [c["t_grasp_s"] - c["t_spawn_s"] for c in binned]
        carry = [c["t_release_s"] - c["t_grasp_s"] for c in binned]
        if binned:
            phases.append((g, ride, carry))
    if not phases:
        return []
    fig, axes = _figure((max(7.0, 1.1 * len(phases) + 4), 4.8), 1, 2)
    labels = [_label(g, many) for g, _, _ in phases]
    for ax, index, title in (
        (axes[0][0], 1, "spawn → grasp (ride and approach)"),
        (axes[0][1], 2, "grasp → release (carry to the container)"),
    ):
        values = [p[index] for p in phases]
        box = ax.boxplot(values, patch_artist=True, widths=0.5)
        for patch, colour in zip(box["boxes"], _colours(len(values)), strict=True):
            patch.set_facecolor(colour)
            patch.set_alpha(0.45)
        ax.set_xticks(
            range(1, len(labels) + 1),
            labels,
            rotation=20 if len(labels) > 2 else 0,
            ha="right" if len(labels) > 2 else "center",
        )
        ax.set_title(title, fontsize=10)
        ax.set_ylabel("time (s)")
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle("Pick cycle time of the binned red cubes")
    return _save(fig, folder, "pick_cycle")


def compute_p99(gs: Sequence[Group], folder: Path) -> list[Path]:
    """Per subsystem (and period, when a variant changes it): the p99 of each run's compute
    time per step as dots, the period — the step's deadline — as a bar."""
    points: dict[tuple[str, float], list[float]] = {}
    for g in gs:
        for r in g.ok:
            for name, t in (r.get("subsystems") or {}).items():
                p99 = (t.get("compute_ms") or {}).get("p99")
                if p99 is not None and t.get("period_ms"):
                    key = (name, float(t["period_ms"]))
                    points.setdefault(key, []).append(max(float(p99), 1e-4))
    if not points:
        return []
    keys = sorted(points)
    fig, ax = _figure((max(6.0, 1.2 * len(keys) + 2.5), 4.8))
    ax = ax[0][0]
    colours = dict(zip(sorted({n for n, _ in keys}), _colours(len(keys)), strict=False))
    for i, (name, period) in enumerate(keys):
        values = points[(name, period)]
        xs = [i + 0.18 * math.sin(2.7 * j) for j in range(len(values))]
        ax.scatter(xs, values, s=22, alpha=0.75, color=colours[name], zorder=3)
        ax.hlines(
            period,
            i - 0.38,
            i + 0.38,
            color="black",
            linewidth=2.2,
            zorder=2,
            label="period (the step's deadline)" if i == 0 else None,
        )
        share = statistics.median(values) / period
        ax.annotate(
            f"{100 * share:.2g} %",
            (i, period),
            textcoords="offset points",
            xytext=(0, 5),
            ha="center",
            fontsize=8,
        )
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(_plain())
    ax.set_xticks(range(len(keys)), [f"{n}\n{p:g} ms" for n, p in keys])
    ax.set_xlim(-0.6, len(keys) - 0.4)
    low = min(min(v) for v in points.values())
    ax.set_ylim(low / 3, max(p for _, p in keys) * 3)
    ax.set_xlabel("subsystem and its period")
    ax.set_ylabel("compute time per step (ms, log scale)")
    ax.set_title(
        "p99 compute time per step of each run (dots) against the period (bar)\n"
        "the figure over each bar: the median p99 as a share of the period",
        fontsize=10,
    )
    ax.grid(axis="y", which="major", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return _save(fig, folder, "compute_p99")


def _integers():
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(integer=True)


def _plain():
    from matplotlib.ticker import FuncFormatter

    return FuncFormatter(lambda v, _: f"{v:g}")


def plant_figures_plot(gs: Sequence[Group], folder: Path, many: bool) -> list[Path]:
    keys: list[str] = []
    for g in gs:
        for r in g.ok:
            keys += [k for k in plant_figures(r) if k not in keys]
    if not keys:
        return []

    def spread(k: str) -> bool:
        vals = [plant_figures(r).get(k) for g in gs for r in g.ok]
        vals = [v for v in vals if v is not None]
        return len(set(vals)) > 1

    shown = [k for k in keys if spread(k)][:9] or keys[:6]
    cols = min(3, len(shown))
    rows_ = math.ceil(len(shown) / cols)
    fig, axes = _figure((4.0 * cols, 3.4 * rows_), rows_, cols)
    labels = [_label(g, many) for g in gs]
    for i, key in enumerate(shown):
        ax = axes[i // cols][i % cols]
        for j, (g, colour) in enumerate(zip(gs, _colours(len(gs)), strict=True)):
            vals = [v for r in g.ok if (v := plant_figures(r).get(key)) is not None]
            xs = [j + 0.12 * math.sin(5.1 * n) for n in range(len(vals))]
            ax.scatter(xs, vals, s=18, alpha=0.7, color=colour)
            if vals:
                ax.hlines(statistics.fmean(vals), j - 0.3, j + 0.3, color=colour, linewidth=2)
        ax.set_xticks(
            range(len(labels)),
            labels,
            rotation=20 if len(labels) > 2 else 0,
            ha="right" if len(labels) > 2 else "center",
            fontsize=8,
        )
        ax.set_title(key, fontsize=10)
        ax.set_ylabel(_unit(key))
        ax.grid(axis="y", alpha=0.3)
    for i in range(len(shown), rows_ * cols):
        axes[i // cols][i % cols].set_visible(False)
    fig.suptitle("The plant's figures per variant (dots: jobs; bars: the mean)")
    return _save(fig, folder, "plant_figures")


UNITS = (
    ("_kwh", "kWh"),
    ("_degc", "°C"),
    ("_mps", "m/s"),
    ("_mm", "mm"),
    ("_ms", "ms"),
    ("_m", "m"),
    ("_s", "s"),
    ("_w", "W"),
    ("_j", "J"),
)
"""Name suffixes of the plants' figures and their units."""


def _unit(key: str) -> str:
    """A figure's axis label with the unit its name (or its parent's) ends with, as the
    plants name their figures: time_in_band_s → s, temp_degc.max → °C."""
    last = key.split(".")[-1]
    for segment in reversed(key.split(".")):
        for suffix, unit in UNITS:
            if segment.endswith(suffix):
                return f"{last} ({unit})"
    return last


def draw(
    found: Sequence[dict[str, Any]], planned: Sequence[dict[str, Any]], folder: Path
) -> list[Path]:
    """Every plot that the reports have data for; the files written."""
    gs = [g for g in groups(found, planned) if g.ok]
    if not gs:
        return []
    folder.mkdir(parents=True, exist_ok=True)
    many = len({g.scenario for g in gs}) > 1
    paths: list[Path] = []
    if any(is_cell(r) for g in gs for r in g.ok):
        paths += binned_rate(gs, folder)
        paths += outcome_vs_speed(gs, folder, many)
        paths += grasp_error(gs, folder, many)
        paths += pick_cycle(gs, folder, many)
    else:
        paths += plant_figures_plot(gs, folder, many)
    paths += compute_p99(gs, folder)
    return paths
