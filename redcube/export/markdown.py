"""Rendering the description to Markdown with LaTeX math, as common code hosts show it.

Inline math is `$…$`; display math is a fenced `math` block, which code hosts render and
which keeps Markdown from touching the backslashes of `\\\\` and `&`. Figures are embedded
as fenced `mermaid` blocks (drawn by the host) followed by links to the diagram files
written beside the document. Text is escaped so that no character of a spec's wording
becomes Markdown syntax; in tables a `|` is escaped everywhere, math included.
"""

from __future__ import annotations

from redcube.export.diagrams import render_text
from redcube.export.document import (
    Block,
    Bullets,
    Document,
    Figure,
    Formula,
    Heading,
    Inline,
    Paragraph,
    Span,
    Table,
)

_SPECIAL = set("\\`*_[]<>|$~#")


def escape(value: str) -> str:
    """Plain text with every Markdown-significant character backslash-escaped."""
    return "".join("\\" + ch if ch in _SPECIAL else ch for ch in value)


def _code(value: str) -> str:
    fence = "``" if "`" in value else "`"
    pad = " " if value.startswith("`") or value.endswith("`") else ""
    return f"{fence}{pad}{value}{pad}{fence}"


def span(s: Span, in_table: bool = False) -> str:
    if s.style == "math":
        body = s.text.replace("|", "\\vert ") if in_table else s.text
        return f"${body}$"
    if s.style == "code":
        out = _code(s.text)
    elif s.style == "em":
        out = f"*{escape(s.text)}*"
    elif s.style == "strong":
        out = f"**{escape(s.text)}**"
    else:
        return escape(s.text).replace("\n", " ")
    return out.replace("|", "\\|") if in_table else out


def inline(content: Inline, in_table: bool = False) -> str:
    return "".join(span(s, in_table) for s in content)


def _table(t: Table) -> list[str]:
    lines = ["| " + " | ".join(escape(h) for h in t.header) + " |",
             "|" + "|".join("---" for _ in t.header) + "|"]
    for row in t.rows:
        lines.append("| " + " | ".join(inline(cell, True) or " " for cell in row) + " |")
    return lines


def _figure(f: Figure, figures_dir: str) -> list[str]:
    caption = f"**Figure {f.number}.** {escape(f.caption)}."
    if figures_dir:
        links = ", ".join(f"[{f.diagram.stem}{ext}]({figures_dir}/{f.diagram.stem}{ext})"
                          for ext in (".dot", ".mmd"))
        caption += f" Files: {links}."
    mermaid = render_text(f.diagram, "mermaid").rstrip("\n")
    return ["```mermaid", mermaid, "```", "", caption]


def block_lines(block: Block, figures_dir: str) -> list[str]:
    if isinstance(block, Heading):
        number = f"{block.number} " if block.number else ""
        return ["#" * block.level + " " + number + inline(block.content)]
    if isinstance(block, Paragraph):
        return [inline(block.content)]
    if isinstance(block, Bullets):
        return [f"- {inline(item)}" for item in block.items]
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Formula):
        return ["```math", block.tex, "```"]
    if isinstance(block, Figure):
        return _figure(block, figures_dir)
    raise TypeError(f"unknown block {block!r}")


def to_markdown(doc: Document) -> str:
    """The document as Markdown; blocks are separated by one blank line."""
    parts = [f"# {escape(doc.title)}"]
    parts += ["\n".join(block_lines(b, doc.figures_dir)) for b in doc.blocks]
    return "\n\n".join(parts) + "\n"
