"""Resolving `module:function` bindings to transition blocks, without running anything else.

A binding may name a module of the `redcube` package, or a Python file that lies beside the
spec (`myblocks:f` is `myblocks.py` in the spec's folder; `pkg.mod:f` is `pkg/mod.py`). Any
other module — `os`, `subprocess`, an installed package — is refused before it is imported,
and the attribute found must carry a `@transition_block` declaration, so a spec cannot make
redcube call an arbitrary function.
"""

from __future__ import annotations

import importlib
import importlib.util
import re
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from redcube.blocks import BlockDecl, declaration

_BINDING = re.compile(
    r"^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*):([A-Za-z_][A-Za-z0-9_]*)$"
)


class BindingError(Exception):
    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint


def resolve_binding(call: str, spec_dir: Path | None) -> tuple[Any, BlockDecl]:
    """The function and its block declaration for `call`; BindingError when it does not resolve."""
    match = _BINDING.match(call or "")
    if not match:
        raise BindingError(
            f"binding '{call}' is not of the form package.module:function",
            hint="e.g. redcube.agents.a1.control:object_in_gripper",
        )
    module_name, attr = match.groups()
    if attr.startswith("_"):
        raise BindingError(f"binding '{call}' names a private function")
    module = _import(module_name, spec_dir, call)
    if not hasattr(module, attr):
        names = [n for n, v in vars(module).items() if declaration(v) is not None]
        import difflib

        close = difflib.get_close_matches(attr, names, n=1, cutoff=0.6)
        raise BindingError(
            f"binding '{call}' does not resolve: module '{module_name}' has no block '{attr}'",
            hint=f"did you mean '{module_name}:{close[0]}'?" if close else None,
        )
    fn = getattr(module, attr)
    decl = declaration(fn)
    if decl is None or not callable(fn):
        raise BindingError(
            f"'{call}' is not a transition block",
            hint="only functions decorated with @redcube.blocks.transition_block can be bound",
        )
    return fn, decl


def _import(module_name: str, spec_dir: Path | None, call: str) -> ModuleType:
    top = module_name.split(".")[0]
    if top == "redcube":
        try:
            return importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            parts = module_name.split(".")
            if exc.name in {".".join(parts[:i]) for i in range(1, len(parts) + 1)}:
                raise BindingError(
                    f"binding '{call}' does not resolve: no module '{module_name}'"
                ) from None
            raise BindingError(f"importing block module '{module_name}' failed: {exc}") from None
        except Exception as exc:  # a module being written may not import yet; say so, located
            raise BindingError(
                f"importing block module '{module_name}' failed: {type(exc).__name__}: {exc}"
            ) from None
    if spec_dir is not None:
        path = spec_dir.joinpath(*module_name.split(".")).with_suffix(".py")
        if path.is_file():
            return _load_local(module_name, path, call)
    raise BindingError(
        f"module '{module_name}' is not a block module",
        hint="blocks live in the redcube package or in a Python file beside the spec",
    )


def _load_local(module_name: str, path: Path, call: str) -> ModuleType:
    key = f"redcube_user_blocks.{path.resolve().as_posix().strip('/').replace('/', '.')[:-3]}"
    if key in sys.modules:
        return sys.modules[key]
    spec = importlib.util.spec_from_file_location(key, path)
    if spec is None or spec.loader is None:
        raise BindingError(f"cannot load block module {path}")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:  # a user's module failing to import is their error, reported
        raise BindingError(f"importing block module '{module_name}' failed: {exc}") from None
    sys.modules[key] = module
    return module
