"""The text of `redcube trace summary`: per behaviour its totals, a strip chart and the
timeline of each subsystem as merged spans (plain aligned text: the same on a terminal, in
a file or a CI log)."""

from __future__ import annotations

from redcube.runtime.trace import TraceSummary
from redcube.view.text import table

STRIP_WIDTH = 60
"""Characters of the strip chart drawn for each subsystem's timeline."""


def summary_lines(data: TraceSummary, segments: int = 12) -> list[str]:
    """What `trace summary` prints: a heading, the totals table, the timelines."""
    header, end = data.header, data.end
    lines = [
        f"trace of {header.get('spec')} (seed {header.get('seed')}"
        + (f", plant {header['plant']}" if header.get("plant") else "")
        + f"): {data.last_ms / 1000:.3f} s simulated, "
        + (f"ended by {end.get('reason')}" if end else "cut short (no end record)")
    ]
    if end and end.get("message"):
        lines.append(f"  {end['message']}")
    subs = sorted(s for s, t in data.timelines.items() if t)
    if not subs:
        return [*lines, "no steps in the trace"]
    lines += ["", *_totals_table(data, subs), ""]
    lines.append(
        "timelines: consecutive steps in one behaviour are one span; ×n = selected n times in a row"
    )
    lines += _strips(data, subs)
    pad = max(len(s) for s in subs) + 1
    for sub in subs:
        timeline = data.timelines[sub]
        shown = timeline if segments == 0 else timeline[:segments]
        spans = [
            f"{s.behaviour}{f' ×{s.entries}' if s.entries > 1 else ''} "
            f"{s.start_ms / 1000:.3f}–{s.end_ms / 1000:.3f} s"
            for s in shown
        ]
        if len(shown) < len(timeline):
            spans.append(f"… {len(timeline) - len(shown)} more (--segments 0 lists all)")
        lines += _wrapped(f"{sub}:".ljust(pad), spans)
    return lines


def _totals_table(data: TraceSummary, subs: list[str]) -> list[str]:
    heads = (
        "subsystem",
        "period",
        "steps",
        "behaviour",
        "entries",
        "spans",
        "steps in it",
        "time s",
        "share",
    )
    rows: list[tuple[str, ...]] = []
    total_ms = max(data.last_ms, 1)
    for sub in subs:
        for i, (name, t) in enumerate(data.behaviours.get(sub, {}).items()):
            first = i == 0
            rows.append(
                (
                    sub if first else "",
                    f"{data.period_ms(sub)} ms" if first else "",
                    str(data.steps[sub]) if first else "",
                    name,
                    str(t.entries),
                    str(t.spans),
                    str(t.steps),
                    f"{t.time_ms / 1000:.3f}",
                    f"{100 * t.time_ms / total_ms:.1f} %",
                )
            )
    return table(heads, rows, right=(1, 2, 4, 5, 6, 7, 8))


def _letters(names: list[str]) -> dict[str, str]:
    """One character per behaviour for the strip chart: its initial when free."""
    taken: dict[str, str] = {}
    for name in names:
        for c in (*name.upper(), *name.lower(), *"0123456789"):
            if c.isalnum() and c not in taken.values():
                taken[name] = c
                break
        else:
            taken[name] = "?"
    return taken


def _strips(data: TraceSummary, subs: list[str]) -> list[str]:
    """A strip chart per subsystem: each character is the behaviour active longest in its
    1/STRIP_WIDTH of the run, or `*` where three or more spans share it (the subsystem
    switches faster than the chart can show)."""
    total = max(data.last_ms, 1)
    width = STRIP_WIDTH
    pad = max(len(s) for s in subs) + 1
    lines = [" " * pad + f"0 s{f'{total / 1000:g} s':>{width - 3}}"]
    for sub in subs:
        names = list(data.behaviours.get(sub, {}))
        letters = _letters(names)
        cells: list[dict[str, float]] = [{} for _ in range(width)]
        spans = [0] * width
        for span in data.timelines[sub]:
            first = span.start_ms * width // total
            last = min(width - 1, max(first, (span.end_ms - 1) * width // total))
            for i in range(first, last + 1):
                lo, hi = i * total / width, (i + 1) * total / width
                overlap = min(hi, span.end_ms) - max(lo, span.start_ms)
                if overlap > 0:
                    cells[i][span.behaviour] = cells[i].get(span.behaviour, 0) + overlap
                    spans[i] += 1
        strip = "".join(
            "*" if n >= 3 else letters[max(c, key=c.__getitem__)] if c else " "
            for c, n in zip(cells, spans, strict=True)
        )
        legend = ", ".join(f"{letters[n]} {n}" for n in names)
        lines.append(f"{sub:<{pad}}{strip}  {legend}" + (", * several" if "*" in strip else ""))
    return lines


def _wrapped(head: str, items: list[str], width: int = 100) -> list[str]:
    """`head` and the items separated by │, wrapped under the first item."""
    lines: list[str] = []
    line = ""
    for item in items:
        if line and len(head) + len(line) + 3 + len(item) > width:
            lines.append(line)
            line = ""
        line += (" │ " if line else "") + item
    lines.append(line)
    return [(head if i == 0 else " " * len(head)) + " " + text for i, text in enumerate(lines)]
