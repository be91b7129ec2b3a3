"""The one root exception and the located diagnostics every user-facing error carries."""

from __future__ import annotations

import re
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

    def render(self, with_excerpt: bool = True) -> str:
        text = f"{self.location}: {self.severity}: {self.message}"
        if with_excerpt:
            excerpt = source_excerpt(self.location)
            if excerpt:
                text += "\n" + excerpt
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


LINE_BREAK = re.compile("\r\n|[\n\r\x85\u2028\u2029]")
"""YAML's line breaks: the loader's line numbers count these, so the excerpt must too."""


def source_excerpt(loc: Location) -> str:
    """The source line at `loc` with a caret under the column ('' when unreadable)."""
    if loc.line <= 0:
        return ""
    try:
        path = Path(loc.file)
        if not path.is_file() or path.stat().st_size > 8 * 1024 * 1024:
            return ""
        text = path.read_bytes().decode("utf-8-sig", errors="replace")
    except OSError:
        return ""
    lines = LINE_BREAK.split(text)
    if loc.line > len(lines):
        return ""
    line = lines[loc.line - 1].replace("\t", " ")
    if len(line) > 200:
        return ""
    # Never echo control characters (a binary file's escapes) to a terminal.
    line = "".join(c if c.isprintable() else "\ufffd" for c in line)
    caret = " " * (max(loc.col, 1) - 1) + "^"
    return f"  {line}\n  {caret}"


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
        return "\n".join(d.render(with_excerpt) for d in self.diagnostics)

    def __str__(self) -> str:
        return self.render(with_excerpt=False)


class RunError(RedcubeError):
    """A run stopped because the spec's semantics were violated at run time."""
