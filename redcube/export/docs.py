"""Writing the formal description of a spec, with its figures beside it.

`redcube docs SPEC -o DIR/NAME.md` writes `DIR/NAME.md` and the folder `DIR/NAME_figures/`
with every diagram the text cites: DOT and Mermaid for Markdown (and SVG when Graphviz is
installed), DOT and PDF for LaTeX (PDF needs Graphviz; the document compiles without it,
showing where each figure goes). The text itself never depends on what is installed, so
regenerating it gives the same bytes on every machine; it names the spec by its path
relative to the document.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from redcube.errors import Diagnostic
from redcube.export.describe import describe
from redcube.export.diagrams import ExportError, diagrams, prepare_folder, write_diagrams
from redcube.export.latex import to_latex_document
from redcube.export.markdown import to_markdown
from redcube.spec import ir

FORMATS = ("md", "latex")
FIGURE_FORMATS = {"md": ("dot", "mermaid", "svg"), "latex": ("dot", "pdf")}


@dataclass
class DocsResult:
    text: str
    paths: list[Path] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def figures_folder(out: Path) -> Path:
    """Where the figures of the document `out` go: `NAME_figures/` beside it."""
    return out.with_name(f"{out.stem}_figures")


def spec_name(spec: Path, out: Path | None) -> str:
    """The spec as the document names it: relative to the document, with '/'."""
    if out is None:
        return spec.name
    rel = os.path.relpath(os.path.abspath(spec), os.path.abspath(out.parent))
    return Path(rel).as_posix()


def render(system: ir.System, diagnostics: list[Diagnostic], fmt: str, *, source: str,
           figures_dir: str) -> str:
    """The description's text in `fmt` ('md' or 'latex')."""
    doc = describe(system, diagnostics, source=source, figures_dir=figures_dir)
    return to_markdown(doc) if fmt == "md" else to_latex_document(doc)


def write_docs(system: ir.System, diagnostics: list[Diagnostic], spec: Path, out: Path | None,
               fmt: str) -> DocsResult:
    """Render the description; with `out`, write it and its figures (ExportError on failure)."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown docs format {fmt!r}")
    folder = figures_folder(out) if out is not None else None
    text = render(system, diagnostics, fmt, source=spec_name(spec, out),
                  figures_dir=folder.name if folder is not None else "")
    result = DocsResult(text)
    if out is None or folder is None:
        return result
    items = diagrams(system)
    warned = False
    for figure_format in FIGURE_FORMATS[fmt]:
        written = write_diagrams(items, folder, figure_format)
        if figure_format in ("svg", "pdf") and written.warnings:
            if not warned:
                result.warnings += written.warnings
            warned = True
            continue
        result.paths += [p for p in written.paths if p not in result.paths]
    result.paths.append(_write_text(out, text))
    return result


def _write_text(out: Path, text: str) -> Path:
    prepare_folder(out.parent)
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ExportError(f"cannot write {out}: {exc.strerror or exc}") from exc
    return out
