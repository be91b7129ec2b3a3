"""The one root exception and the located diagnostics every user-facing error carries."""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True, order=True)
class Location:
    """A place in a source file; line and column are 1-based."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in a user's file: where, how bad, what, and how to fix it."""

    location: Location
    message: str
    severity: str = "error"  # "error" or "warning"
    hint: str | None = None

    def render(self, with_excerpt: bool = True, lines: Sequence[str] | None = None) -> str:
        """The diagnostic as printed; `lines` are its file's (see `source_lines`), when the
        caller has them: a file read for every one of thousands of diagnostics is slow."""
        text = f"{self.location}: {self.severity}: {self.message}"
        if with_excerpt:
            excerpt = source_excerpt(self.location, lines)
            if excerpt:
                text += "\n" + excerpt
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


LINE_BREAK = re.compile("\r\n|[\n\r\x85\u2028\u2029]")
"""YAML's line breaks: the loader's line numbers count these, so the excerpt must too."""


def source_lines(file: str) -> list[str] | None:
    """The lines of a file as the loader counts them (None when it cannot be read)."""
    try:
        path = Path(file)
        if not path.is_file() or path.stat().st_size > 8 * 1024 * 1024:
            return None
        text = path.read_bytes().decode("utf-8-sig", errors="replace")
    except (OSError, ValueError):
        return None
    return LINE_BREAK.split(text)


def source_excerpt(loc: Location, lines: Sequence[str] | None = None) -> str:
    """The source line at `loc` with a caret under the column ('' when unreadable);
    `lines` are the file's, when the caller has read them already."""
    if loc.line <= 0:
        return ""
    if lines is None:
        lines = source_lines(loc.file)
    if lines is None:
        return ""
    if loc.line > len(lines):
        return ""
    line = lines[loc.line - 1].replace("\t", " ")
    if len(line) > 200:
        return ""
    # Never echo control characters (a binary file's escapes) to a terminal.
    line = "".join(c if c.isprintable() else "\ufffd" for c in line)
    caret = " " * (max(loc.col, 1) - 1) + "^"
    return f"  {line}\n  {caret}"


def render_all(diagnostics: Iterable[Diagnostic], with_excerpt: bool = True) -> str:
    """Diagnostics as printed, one after the other; each file is read once for the excerpts."""
    files: dict[str, list[str] | None] = {}
    out = []
    for d in diagnostics:
        lines = None
        if with_excerpt and d.location.line > 0:
            if d.location.file not in files:
                files[d.location.file] = source_lines(d.location.file)
            lines = files[d.location.file]
        out.append(d.render(with_excerpt and lines is not None, lines))
    return "\n".join(out)


class RedcubeError(Exception):
    """Root of every error redcube raises on purpose (bad input, failed contract)."""


@dataclass
class SpecError(RedcubeError):
    """A user file (spec, scenario) is invalid; carries every diagnostic found."""

    diagnostics: list[Diagnostic] = field(default_factory=list)

    def __post_init__(self) -> None:
        super().__init__(self.render(with_excerpt=False))

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    def render(self, with_excerpt: bool = True) -> str:
        return render_all(self.diagnostics, with_excerpt)

    def __str__(self) -> str:
        return self.render(with_excerpt=False)


class RunError(RedcubeError):
    """A run stopped because the spec's semantics were violated at run time; `location` is
    the place in the spec to blame (a block, a condition, a transition), when there is one,
    and the message starts with it as `file:line:col: `."""

    def __init__(self, message: str, location: Location | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.location = location if location is not None and location.line > 0 else None

    def __str__(self) -> str:
        return f"{self.location}: {self.message}" if self.location else self.message


class SnapshotError(RunError):
    """A run's state cannot be snapshot or restored: its plant (or what watches it) does not
    support it, or a snapshot is restored into a run of another system."""


def did_you_mean(name: str, candidates: Iterable[str], prefix: str = "") -> str | None:
    """'did you mean …?' for the closest candidate (written after `prefix`), or None."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean '{prefix}{matches[0]}'?" if matches else None
