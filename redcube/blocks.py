"""Transition blocks: the Python callables a spec's data-flow graphs may bind.

A block is a plain function decorated with `transition_block`, which declares the names and
types it reads, the names and types it writes, and its constant parameters. A spec can bind
only such functions, so it can never name `os:system` or any other callable. The decorator
stores the declaration on the function and changes nothing else: the function stays directly
callable in tests.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

from redcube.spec.types import ValueType, parse_block_type

ATTRIBUTE = "__redcube_block__"
_SIZED = re.compile(r"^\s*vector\[([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)\]\s*$")


def port_type(text: str) -> tuple[ValueType, str | None]:
    """A port's short type string read: its type, and for 'vector[PARAM]' or
    'vector[PARAM.KEY...]' the parameter path that gives the vector's length (the type
    itself is then 'vector', of any length, until a use of the block puts it in)."""
    match = _SIZED.match(text)
    if match:
        return ValueType("vector"), match.group(1)
    return parse_block_type(text), None


def size_from_params(path: str, params: Mapping[str, Any]) -> int | str:
    """The length that a port's `vector[PATH]` names in a block use's parameters: the value
    at PATH, a whole number >= 1 or the length of a list; a text saying what is wrong if not."""
    value: Any = params
    for key in path.split("."):
        if not isinstance(value, Mapping) or key not in value:
            return f"its parameters have no '{path}'"
        value = value[key]
    if isinstance(value, list | tuple) and value:
        return len(value)
    if isinstance(value, int) and not isinstance(value, bool) and value >= 1:
        return value
    return f"its parameter '{path}' is {value!r}, neither a whole number >= 1 nor a list"


@dataclass(frozen=True)
class BlockDecl:
    """What a transition block reads, writes and takes as constant parameters."""

    name: str
    reads: Mapping[str, ValueType]
    writes: Mapping[str, ValueType]
    params: Mapping[str, Any]  # name -> default (inspect.Parameter.empty when required)
    latex: str | None
    doc: str
    ensures: str | None = None  # a condition over the ports that every result satisfies
    sized: Mapping[str, str] = field(default_factory=dict)
    """Ports whose vector length a parameter gives ('vector[robot.joints]'): port → the
    parameter path; each use of the block puts the length in (reads and writes alike)."""


def read_ports(
    reads: Mapping[str, str], writes: Mapping[str, str]
) -> tuple[dict[str, ValueType], dict[str, ValueType], dict[str, str]]:
    """The reads' and writes' types from their short strings, and the ports sized by a
    parameter (a name read and written has one length)."""
    sized: dict[str, str] = {}
    out: list[dict[str, ValueType]] = []
    for ports in (reads, writes):
        types = {}
        for name, text in ports.items():
            types[name], path = port_type(text)
            if path is not None:
                sized[name] = path
        out.append(types)
    return out[0], out[1], sized


F = TypeVar("F", bound=Callable[..., Any])


def transition_block(
    *,
    reads: Mapping[str, str],
    writes: Mapping[str, str],
    params: tuple[str, ...] = (),
    latex: str | None = None,
    ensures: str | None = None,
) -> Callable[[F], F]:
    """Declare a function as a transition block.

    `reads` and `writes` map port names to short type strings ('pose', 'float', 'vector[6]',
    'enum', 'bool', 'int', 'image', 'any'); 'vector[PARAM]' (or 'vector[PARAM.KEY]') is a
    vector as long as the parameter says — its value there, a whole number, or the length of
    a list — checked for each use of the block with that use's parameters. The function
    takes the reads and the params as keyword arguments and returns a dict with exactly the
    `writes` keys. `ensures`, a
    condition over the ports (e.g. "0 <= w_e and w_e <= w_max"), is the block's contract:
    `redcube check` assumes its results satisfy it (otherwise they are any values of their
    types), and the tests of the block should show that they do.
    """

    def wrap(fn: F) -> F:
        sig = inspect.signature(fn)
        names = set(sig.parameters)
        expected = set(reads) | set(params)
        if names != expected:
            raise TypeError(
                f"block {fn.__qualname__}: parameters {sorted(names)} must be exactly the "
                f"declared reads and params {sorted(expected)}"
            )
        defaults = {p: sig.parameters[p].default for p in params}
        read_types, write_types, sized = read_ports(reads, writes)
        for port, path in sized.items():
            if path.split(".")[0] not in params:
                raise TypeError(
                    f"block {fn.__qualname__}: port '{port}' is sized by '{path}', "
                    "which is not one of its params"
                )
        decl = BlockDecl(
            name=fn.__name__,
            reads=read_types,
            writes=write_types,
            params=defaults,
            latex=latex,
            doc=inspect.cleandoc(fn.__doc__ or "").split("\n\n")[0].replace("\n", " "),
            ensures=ensures,
            sized=sized,
        )
        setattr(fn, ATTRIBUTE, decl)
        return fn

    return wrap


def declaration(obj: Any) -> BlockDecl | None:
    """The block declaration of `obj`, or None when it is not a transition block."""
    decl = getattr(obj, ATTRIBUTE, None)
    return decl if isinstance(decl, BlockDecl) else None
