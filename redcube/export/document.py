"""The neutral formal description: headings, paragraphs, tables, formulas and figures.

`redcube.export.describe` fills one `Document` from the checked intermediate form;
`redcube.export.markdown` and `redcube.export.latex` render it. Running text is a tuple of
spans, each plain text, code (a name from the spec), emphasis, or inline LaTeX math, so each
renderer escapes text its own way and passes math through untouched.
"""

from __future__ import annotations

from dataclasses import dataclass

from redcube.export.diagrams import Diagram


@dataclass(frozen=True)
class Span:
    """Inline content. `style` is 'text', 'code', 'em', 'strong' or 'math' (LaTeX)."""

    text: str
    style: str = "text"


Inline = tuple[Span, ...]


def text(value: str) -> Span:
    return Span(value)


def code(value: str) -> Span:
    return Span(value, "code")


def em(value: str) -> Span:
    return Span(value, "em")


def strong(value: str) -> Span:
    return Span(value, "strong")


def math(value: str) -> Span:
    return Span(value, "math")


@dataclass(frozen=True)
class Heading:
    level: int  # 1 the title, 2 a section, 3 and 4 below
    number: str  # "2.1.3", or "" for none
    content: Inline


@dataclass(frozen=True)
class Paragraph:
    content: Inline


@dataclass(frozen=True)
class Bullets:
    items: tuple[Inline, ...]


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[Inline, ...], ...]
    widths: tuple[str, ...]  # LaTeX column types, e.g. ("l", "p{5cm}")


@dataclass(frozen=True)
class Formula:
    """Display math, one LaTeX expression (may use amsmath environments such as aligned)."""

    tex: str


@dataclass(frozen=True)
class Figure:
    """A diagram, drawn from the files `stem.<ext>` in the figures folder."""

    number: int
    caption: str
    diagram: Diagram


Block = Heading | Paragraph | Bullets | Table | Formula | Figure


@dataclass(frozen=True)
class Document:
    title: str
    blocks: tuple[Block, ...]
    figures_dir: str  # relative to the document, with '/' separators ('' for none)
