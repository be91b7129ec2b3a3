"""Transition blocks: the Python callables a spec's data-flow graphs may bind.

A block is a plain function decorated with `transition_block`, which declares the names and
types it reads, the names and types it writes, and its constant parameters. A spec can bind
only such functions, so it can never name `os:system` or any other callable. The decorator
stores the declaration on the function and changes nothing else: the function stays directly
callable in tests.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from redcube.spec.types import ValueType, parse_block_type

ATTRIBUTE = "__redcube_block__"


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
    'enum', 'bool', 'int', 'image', 'any'). The function takes the reads and the params as
    keyword arguments and returns a dict with exactly the `writes` keys. `ensures`, a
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
        decl = BlockDecl(
            name=fn.__name__,
            reads={k: parse_block_type(v) for k, v in reads.items()},
            writes={k: parse_block_type(v) for k, v in writes.items()},
            params=defaults,
            latex=latex,
            doc=inspect.cleandoc(fn.__doc__ or "").split("\n\n")[0].replace("\n", " "),
            ensures=ensures,
        )
        setattr(fn, ATTRIBUTE, decl)
        return fn

    return wrap


def declaration(obj: Any) -> BlockDecl | None:
    """The block declaration of `obj`, or None when it is not a transition block."""
    decl = getattr(obj, ATTRIBUTE, None)
    return decl if isinstance(decl, BlockDecl) else None
