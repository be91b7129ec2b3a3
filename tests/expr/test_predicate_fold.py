"""The predicate tree's shape is known in one place (Node.parts): walk and fold visit every
node of every kind, the solver's arithmetic of a block's contract included."""

from __future__ import annotations

from redcube.expr.bound import Lit, Ref, Var
from redcube.expr.parse import And, Cmp, Node, Not, Or, fold, parse_predicate, walk
from redcube.expr.render import to_unicode
from redcube.expr.smt import Arith
from redcube.spec.types import ValueType

FLOAT = ValueType("float")


def _var(name: str) -> Var:
    return Var(0, Ref("memory", name, None, FLOAT))


def test_walk_reaches_the_names_inside_a_contract_s_arithmetic() -> None:
    tree = Cmp(0, "<=", Arith(0, "+", _var("a"), _var("b")), _var("c"))
    assert [n.ref.name for n in walk(tree) if isinstance(n, Var)] == ["a", "b", "c"]


def test_fold_gives_each_node_its_parts_values_in_order() -> None:
    tree = parse_predicate("not (a and b) or c == 1")

    def shape(n: Node, parts: list[str]) -> str:
        return f"{type(n).__name__}({', '.join(parts)})" if parts else type(n).__name__

    assert fold(tree, shape) == "Or(Not(And(Name, Name)), Cmp(Name, Const))"
    assert [type(n).__name__ for n in walk(tree)] == [
        "Or", "Not", "And", "Name", "Name", "Cmp", "Name", "Const"]
    assert isinstance(tree, Or) and isinstance(tree.operands[0], Not)
    assert isinstance(tree.operands[0].operand, And)


def test_rendering_brackets_what_binds_less_tightly() -> None:
    cases = {
        "not (a and b) or c == 1": "¬(a ∧ b) ∨ c = 1",
        "not a == 1": "¬(a = 1)",
        "not not a": "¬¬a",
        "(a or b) and c": "(a ∨ b) ∧ c",
        "(a and b) == c": "(a ∧ b) = c",
    }
    for text, shown in cases.items():
        assert to_unicode(parse_predicate(text)) == shown, text
    assert to_unicode(Not(0, Lit(0, True, ValueType("bool")))) == "¬true"
