"""Rendering the description to a LaTeX document that pdflatex compiles as it is.

Only packages of a basic TeX installation are used (amsmath, amssymb, graphicx, geometry,
longtable, array). Text is escaped character by character: the ten special characters,
and the Unicode a spec's wording is likely to hold (dashes, arrows, Greek, degrees); any
other character outside Latin-1 becomes `?` rather than an error. Figures are PDF files
rendered by Graphviz beside the document; a missing file prints a framed note instead of
stopping the compilation. Figures are not floats, so they stay where the text cites them.
"""

from __future__ import annotations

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

_SPECIAL = {
    "\\": "\\textbackslash{}", "{": "\\{", "}": "\\}", "$": "\\$", "&": "\\&", "#": "\\#",
    "%": "\\%", "_": "\\_", "^": "\\textasciicircum{}", "~": "\\textasciitilde{}",
    "<": "\\textless{}", ">": "\\textgreater{}", "|": "\\textbar{}", '"': "''",
}
_UNICODE = {
    "—": "---", "–": "--", "‘": "`", "’": "'", "“": "``", "”": "''", "…": "\\ldots{}",
    "°": "\\ensuremath{^\\circ}", "×": "\\ensuremath{\\times}", "·": "\\ensuremath{\\cdot}",
    "←": "\\ensuremath{\\leftarrow}", "→": "\\ensuremath{\\rightarrow}",
    "↦": "\\ensuremath{\\mapsto}", "≤": "\\ensuremath{\\leq}", "≥": "\\ensuremath{\\geq}",
    "≠": "\\ensuremath{\\neq}", "¬": "\\ensuremath{\\neg}", "∧": "\\ensuremath{\\land}",
    "∨": "\\ensuremath{\\lor}", "±": "\\ensuremath{\\pm}", "\u00a0": "~",
    **{ch: f"\\ensuremath{{\\{name}}}" for ch, name in {
        "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "epsilon", "θ": "theta",
        "λ": "lambda", "μ": "mu", "π": "pi", "σ": "sigma", "τ": "tau", "φ": "varphi",
        "ω": "omega", "Δ": "Delta", "Θ": "Theta", "Σ": "Sigma", "Φ": "Phi", "Ω": "Omega",
    }.items()},
}
PREAMBLE = r"""\documentclass[a4paper,10pt]{article}
\usepackage[utf8]{inputenc}
\usepackage{amsmath,amssymb}
\usepackage{graphicx}
\usepackage[margin=2cm]{geometry}
\usepackage{longtable,array}
\setlength{\parindent}{0pt}
\setlength{\parskip}{0.5em}
\sloppy
"""
_HEADINGS = {2: "section", 3: "subsection", 4: "subsubsection"}


def escape(value: str) -> str:
    """Plain text as LaTeX source that prints it."""
    out = []
    for ch in value:
        if ch in _SPECIAL:
            out.append(_SPECIAL[ch])
        elif ch in _UNICODE:
            out.append(_UNICODE[ch])
        elif ch == "\n":
            out.append(" ")
        elif ord(ch) < 0x20:
            continue
        elif ord(ch) > 0xFF:
            out.append("?")
        else:
            out.append(ch)
    return "".join(out)


def _breakable(tex: str) -> str:
    """Let long names (module paths, wiring lists) break after '.', ':', ',' and '_'."""
    for mark in (".", ":", ",", "\\_"):
        tex = tex.replace(mark, mark + "\\allowbreak{}")
    return tex


def span(s: Span) -> str:
    if s.style == "math":
        return f"${s.text}$"
    if s.style == "code":
        return f"\\texttt{{{_breakable(escape(s.text))}}}"
    if s.style == "em":
        return f"\\emph{{{escape(s.text)}}}"
    if s.style == "strong":
        return f"\\textbf{{{escape(s.text)}}}"
    return escape(s.text)


def inline(content: Inline) -> str:
    return "".join(span(s) for s in content)


def _table(t: Table) -> list[str]:
    header = " & ".join(f"\\textbf{{{escape(h)}}}" for h in t.header) + " \\\\"
    lines = ["{\\small", f"\\begin{{longtable}}{{{''.join(t.widths)}}}", "\\hline", header,
             "\\hline", "\\endhead"]
    lines += [" & ".join(inline(cell) for cell in row) + " \\\\" for row in t.rows]
    lines += ["\\hline", "\\end{longtable}", "}"]
    return lines


def _figure(f: Figure, figures_dir: str) -> list[str]:
    caption = f"Figure {f.number}: {escape(f.caption)}."
    if not figures_dir:
        return [f"\\begin{{center}}\\fbox{{{caption} (not rendered)}}\\end{{center}}"]
    pdf = f"{figures_dir}/{f.diagram.stem}.pdf"
    dot = escape(f"{figures_dir}/{f.diagram.stem}.dot")
    missing = (f"\\fbox{{\\parbox{{0.8\\linewidth}}{{\\centering Render \\texttt{{{dot}}} "
               f"with Graphviz: \\texttt{{dot -Tpdf}}}}}}")
    size = "width=\\linewidth,height=0.45\\textheight,keepaspectratio"
    graphic = f"\\includegraphics[{size}]{{{pdf}}}"
    return ["\\begin{center}", f"\\IfFileExists{{{pdf}}}{{{graphic}}}{{{missing}}}", "",
            f"{{\\small {caption}}}", "\\end{center}"]


def block_lines(block: Block, figures_dir: str) -> list[str]:
    if isinstance(block, Heading):
        number = f"{block.number} " if block.number else ""
        command = _HEADINGS.get(block.level, "paragraph")
        return [f"\\{command}*{{{escape(number)}{inline(block.content)}}}"]
    if isinstance(block, Paragraph):
        return [inline(block.content)]
    if isinstance(block, Bullets):
        return ["\\begin{itemize}", *(f"\\item {inline(i)}" for i in block.items), "\\end{itemize}"]
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Formula):
        return ["\\[", block.tex, "\\]"]
    if isinstance(block, Figure):
        return _figure(block, figures_dir)
    raise TypeError(f"unknown block {block!r}")


def to_latex_document(doc: Document) -> str:
    """A complete document, from `\\documentclass` to `\\end{document}`."""
    head = f"\\title{{{escape(doc.title)}}}\n\\author{{}}\n\\date{{}}\n"
    parts = [PREAMBLE + head + "\\begin{document}\n\\maketitle"]
    parts += ["\n".join(block_lines(b, doc.figures_dir)) for b in doc.blocks]
    parts.append("\\end{document}")
    return "\n\n".join(parts) + "\n"
