"""Predicates as the formalism writes them: Unicode for diagrams, LaTeX for the description."""

from __future__ import annotations

from collections.abc import Callable, Mapping

from redcube.expr.bound import Lit, Var
from redcube.expr.parse import And, Cmp, Const, Name, New, Node, Not, Or, fold

_UNI_OPS = {"==": "=", "!=": "≠", "<": "<", "<=": "≤", ">": ">", ">=": "≥"}
_TEX_OPS = {"==": "=", "!=": "\\neq", "<": "<", "<=": "\\leq", ">": ">", ">=": "\\geq"}
_PREC = {Or: 1, And: 2, Not: 3}


def to_unicode(node: Node) -> str:
    """E.g. '¬new(x_r) ∧ STATUS = FREE'."""
    return _render(node, _unicode_leaf, "¬", " ∧ ", " ∨ ", _UNI_OPS, ("(", ")"))


def to_latex(node: Node, symbols: Mapping[str, str] | None = None) -> str:
    """E.g. '\\neg \\mathrm{new}(x_r) \\land \\mathit{STATUS} = \\mathrm{FREE}'.

    `symbols` maps a name (or 'buffer.field', or a buffer for new()) to its LaTeX symbol.
    """
    symbols = symbols or {}
    return _render(
        node,
        lambda n: _latex_leaf(n, symbols),
        "\\neg ",
        " \\land ",
        " \\lor ",
        _TEX_OPS,
        ("\\left(", "\\right)"),
    )


def _render(
    node: Node,
    leaf: Callable[[Node], str],
    neg: str,
    conj: str,
    disj: str,
    ops: Mapping[str, str],
    parens: tuple[str, str],
) -> str:
    def inside(part: tuple[str, int], need: int) -> str:
        text, prec = part
        return f"{parens[0]}{text}{parens[1]}" if prec < need else text

    def visit(n: Node, parts: list[tuple[str, int]]) -> tuple[str, int]:
        """The node's text and how tightly it binds (a leaf binds tightest)."""
        if isinstance(n, Not):  # ¬ binds tighter than ∧ and ∨, and a comparison is bracketed
            need = 5 if isinstance(n.operand, Cmp) else _PREC[Not]
            return neg + inside(parts[0], need), _PREC[Not]
        if isinstance(n, (And, Or)):
            prec = _PREC[type(n)]
            sep = conj if isinstance(n, And) else disj
            return sep.join(inside(p, prec) for p in parts), prec
        if isinstance(n, Cmp):
            # An operand may itself be a condition, as in `(a and b) == c`.
            return f"{inside(parts[0], 5)} {ops[n.op]} {inside(parts[1], 5)}", 4
        return leaf(n), 6

    return fold(node, visit)[0]


def _value_text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _unicode_leaf(n: Node) -> str:
    if isinstance(n, New):
        return f"new({n.buffer})"
    if isinstance(n, Var):
        return n.ref.dotted
    if isinstance(n, Name):
        return n.dotted
    if isinstance(n, (Lit, Const)):
        return _value_text(n.value)
    return "?"


def _tex_ident(text: str) -> str:
    return "\\mathit{" + text.replace("_", "\\_") + "}"


def _latex_leaf(n: Node, symbols: Mapping[str, str]) -> str:
    if isinstance(n, New):
        return "\\mathrm{new}(" + symbols.get(n.buffer, _tex_ident(n.buffer)) + ")"
    if isinstance(n, Var) or isinstance(n, Name):
        dotted = n.ref.dotted if isinstance(n, Var) else n.dotted
        return symbols.get(dotted, _tex_ident(dotted))
    if isinstance(n, (Lit, Const)):
        if isinstance(n.value, bool):
            return "\\mathrm{" + _value_text(n.value) + "}"
        if isinstance(n.value, str):
            return "\\mathrm{" + n.value.replace("_", "\\_") + "}"
        return str(n.value)
    return "?"
