"""The predicate language of initial, terminal and `when` conditions."""

from redcube.expr.parse import (
    And,
    Cmp,
    Const,
    ExprError,
    Name,
    New,
    Node,
    Not,
    Or,
    parse_predicate,
)

__all__ = [
    "And",
    "Cmp",
    "Const",
    "ExprError",
    "Name",
    "New",
    "Node",
    "Not",
    "Or",
    "parse_predicate",
]
