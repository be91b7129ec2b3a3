"""Plain-text tables: aligned columns that read the same on a terminal, in a file or a CI
log (no box drawing, no folding at the terminal's width)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def table(
    heads: Sequence[str], rows: Iterable[Sequence[str]], right: Iterable[int] = ()
) -> list[str]:
    """The lines of a table: the heads, a rule, the rows; columns in `right` right-aligned."""
    rows = [tuple(r) for r in rows]
    right = set(right)
    widths = [
        max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(heads)
    ]

    def fmt(row: Sequence[str]) -> str:
        cells = (
            c.rjust(w) if i in right else c.ljust(w)
            for i, (c, w) in enumerate(zip(row, widths, strict=True))
        )
        return "  ".join(cells).rstrip()

    return [fmt(heads), "  ".join("-" * w for w in widths), *map(fmt, rows)]
