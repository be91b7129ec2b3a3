"""Reading what a Python file beside a spec declares, from its source, without running it.

`redcube validate`, `diagram` and `docs` execute no code of the user's: the declaration of
a block in a file beside the spec is read from the file's syntax tree — the
`@transition_block(...)` decorator's arguments must be literals — and so is a plant's
`devices` (calls of `channel`, `effector`, `receptor` or `DeviceDecl` with literal
arguments) and its class flags. Only `redcube run` imports the files.
"""

from __future__ import annotations

import ast
import inspect
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from redcube.blocks import BlockDecl, read_ports

MAX_SOURCE_BYTES = 2 * 1024 * 1024
MAX_IMPORT_DEPTH = 5
PLANT_FLAGS = ("supports_gui", "supports_video", "accepts_scenario", "default_duration_s")
CODE_METHODS = ("declare_devices", "check")
"""Plant methods whose results validate cannot know without running the plant's code."""


class StaticError(Exception):
    """The source does not say, in literals, what validate needs."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint


class CodeDefault:
    """A block parameter's default that is not a literal: known only when the code runs."""

    def __repr__(self) -> str:
        return "(set in code)"

    __str__ = __repr__


def _module_tree(path: Path) -> ast.Module:
    try:
        if path.stat().st_size > MAX_SOURCE_BYTES:
            raise StaticError(f"{path.name} is larger than {MAX_SOURCE_BYTES // 1024} KiB")
        text = path.read_text(encoding="utf-8")
        return ast.parse(text, filename=str(path))
    except SyntaxError as exc:
        raise StaticError(f"{path.name}:{exc.lineno}: syntax error: {exc.msg}") from None
    except (OSError, UnicodeDecodeError, ValueError, RecursionError, MemoryError) as exc:
        raise StaticError(f"cannot read {path.name}: {exc}") from None


def _definitions(path: Path, name: str, depth: int = 0) -> tuple[Path, ast.stmt] | None:
    """The top-level `def`/`class` called `name` in the file, following
    `from SIBLING import name` into files of the same folder."""
    tree = _module_tree(path)
    found: tuple[Path, ast.stmt] | None = None
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name == name:
            found = (path, node)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            for alias in node.names:
                if (alias.asname or alias.name) == name and depth < MAX_IMPORT_DEPTH:
                    sibling = path.parent.joinpath(*node.module.split(".")).with_suffix(".py")
                    if _is_file(sibling):
                        found = _definitions(sibling, alias.name, depth + 1)
    return found


def _is_file(path: Path) -> bool:
    """Whether `path` is a file; False for a name the file system refuses (too long)."""
    try:
        return path.is_file()
    except OSError:
        return False


def names_defined(path: Path) -> list[str]:
    """Top-level functions and classes of a file (for 'did you mean')."""
    try:
        tree = _module_tree(path)
    except StaticError:
        return []
    return [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))]


def _literal(node: ast.AST, what: str) -> Any:
    try:
        return ast.literal_eval(node)
    except (ValueError, TypeError, SyntaxError, RecursionError, MemoryError):
        raise StaticError(
            f"{what} is not a literal",
            hint="validate reads declarations without running your code: write literals",
        ) from None


def _ends_with(func: ast.AST, name: str) -> bool:
    return (isinstance(func, ast.Name) and func.id == name) or (
        isinstance(func, ast.Attribute) and func.attr == name
    )


# -- blocks ---------------------------------------------------------------------------------


def read_block(path: Path, name: str) -> BlockDecl | None:
    """The block declaration of `name` in `path`; None when `name` is defined there but is
    not a transition block; StaticError when it cannot be read without running code."""
    found = _definitions(path, name)
    if found is None:
        raise KeyError(name)
    where, node = found
    if not isinstance(node, ast.FunctionDef):
        return None
    decorator = next(
        (
            d
            for d in node.decorator_list
            if isinstance(d, ast.Call) and _ends_with(d.func, "transition_block")
        ),
        None,
    )
    if decorator is None:
        return None
    if decorator.args:
        raise StaticError(f"block '{name}': transition_block takes keyword arguments only")
    kwargs = {
        k.arg: _literal(k.value, f"block '{name}': the argument '{k.arg}'")
        for k in decorator.keywords
        if k.arg is not None
    }
    return _block_decl(node, kwargs, where)


def _block_decl(node: ast.FunctionDef, kwargs: dict[str, Any], where: Path) -> BlockDecl:
    name = node.name
    reads, writes = kwargs.get("reads", {}), kwargs.get("writes", {})
    params = tuple(kwargs.get("params", ()))
    latex = kwargs.get("latex")
    for what, value in (("reads", reads), ("writes", writes)):
        if not isinstance(value, dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in value.items()
        ):
            raise StaticError(f"block '{name}': '{what}' must map names to type strings")
    if not all(isinstance(p, str) for p in params) or not (latex is None or isinstance(latex, str)):
        raise StaticError(f"block '{name}': 'params' must be names and 'latex' a string")
    args = node.args
    positional = [*args.posonlyargs, *args.args]
    names = [a.arg for a in [*positional, *args.kwonlyargs]]
    expected = set(reads) | set(params)
    if set(names) != expected or args.vararg or args.kwarg:
        raise StaticError(
            f"block {name}: parameters {sorted(names)} must be exactly the declared reads and "
            f"params {sorted(expected)}"
        )
    defaults: dict[str, Any] = {}
    for arg, default in zip(
        positional[len(positional) - len(args.defaults) :], args.defaults, strict=True
    ):
        defaults[arg.arg] = _default(default)
    for arg, kw_default in zip(args.kwonlyargs, args.kw_defaults, strict=True):
        if kw_default is not None:
            defaults[arg.arg] = _default(kw_default)
    try:
        read_types, write_types, sized = read_ports(reads, writes)
    except ValueError as exc:
        raise StaticError(f"block '{name}' in {where.name}: {exc}") from None
    for port, path in sized.items():
        if path.split(".")[0] not in params:
            raise StaticError(
                f"block '{name}' in {where.name}: port '{port}' is sized by '{path}', "
                "which is not one of its params"
            )
    return BlockDecl(
        name=name,
        reads=read_types,
        writes=write_types,
        params={p: defaults.get(p, inspect.Parameter.empty) for p in params},
        latex=latex,
        doc=inspect.cleandoc(ast.get_docstring(node) or "").split("\n\n")[0].replace("\n", " "),
        ensures=kwargs.get("ensures") if isinstance(kwargs.get("ensures"), str) else None,
        sized=sized,
    )


def _default(node: ast.AST) -> Any:
    try:
        return ast.literal_eval(node)
    except (ValueError, TypeError, SyntaxError, RecursionError, MemoryError):
        return CodeDefault()


# -- plants ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class StaticPlant:
    """What a plant class in a file beside the spec says of itself, read from its source.

    `devices` is None when the class computes its devices in code (`declare_devices`);
    `code_methods` names the methods of the class validate cannot run.
    """

    name: str
    file: Path
    devices: dict[str, Any] | None
    flags: dict[str, Any] = field(default_factory=dict)
    code_methods: tuple[str, ...] = ()


def read_plant(path: Path, name: str, depth: int = 0) -> StaticPlant | None:
    """The plant class `name` of `path` as its source declares it; None when `name` is not
    a class derived from Plant; StaticError when its devices are not literals."""
    found = _definitions(path, name)
    if found is None:
        raise KeyError(name)
    where, node = found
    if not isinstance(node, ast.ClassDef) or depth > MAX_IMPORT_DEPTH:
        return None
    base: StaticPlant | None = None
    derived = False
    for b in node.bases:
        if _ends_with(b, "Plant"):
            derived = True
        elif isinstance(b, ast.Name):
            try:
                base = read_plant(where, b.id, depth + 1)
            except KeyError:
                base = None
            derived = derived or base is not None
    if not derived:
        return None
    devices = dict(base.devices) if base and base.devices is not None else {}
    flags = dict(base.flags) if base else {}
    methods = set(base.code_methods) if base else set()
    computed = base is not None and base.devices is None
    for stmt in node.body:
        target, value = _assignment(stmt)
        if target == "devices" and value is not None:
            devices, computed = _devices(value, name), False
        elif target in PLANT_FLAGS and value is not None:
            try:  # a flag computed in code is left to the run, which knows it
                flags[target] = ast.literal_eval(value)
            except (ValueError, TypeError, SyntaxError, RecursionError, MemoryError):
                flags.pop(target, None)
        elif isinstance(stmt, ast.FunctionDef) and stmt.name in CODE_METHODS:
            methods.add(stmt.name)
            computed = computed or stmt.name == "declare_devices"
    return StaticPlant(name, where, None if computed else devices, flags, tuple(sorted(methods)))


def _assignment(stmt: ast.stmt) -> tuple[str | None, ast.AST | None]:
    if isinstance(stmt, ast.Assign) and len(stmt.targets) == 1:
        target = stmt.targets[0]
        return (target.id if isinstance(target, ast.Name) else None), stmt.value
    if isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name):
        return stmt.target.id, stmt.value
    return None, None


_DEVICE_CALLS = ("channel", "effector", "receptor", "DeviceDecl")


def _devices(node: ast.AST, plant: str) -> dict[str, Any]:
    """Evaluate a `devices = {...}` mapping built from literals and the contract's helpers."""
    from redcube.plants import base as contract

    calls = {name: getattr(contract, name) for name in _DEVICE_CALLS}

    def value(n: ast.AST) -> Any:
        if isinstance(n, ast.Dict):
            if any(k is None for k in n.keys):
                raise StaticError(f"plant {plant}: devices: '**' is not a literal")
            return {value(k): value(v) for k, v in zip(n.keys, n.values, strict=True)}  # type: ignore[arg-type]
        if isinstance(n, (ast.List, ast.Tuple)):
            items = [value(e) for e in n.elts]
            return items if isinstance(n, ast.List) else tuple(items)
        if isinstance(n, ast.Call):
            func = n.func
            fname = func.id if isinstance(func, ast.Name) else getattr(func, "attr", None)
            if fname not in calls:
                raise StaticError(
                    f"plant {plant}: devices calls {fname or 'something'}(), not one of "
                    + ", ".join(_DEVICE_CALLS),
                    hint="validate reads the devices without running your code",
                )
            args = [value(a) for a in n.args]
            kwargs = {k.arg: value(k.value) for k in n.keywords if k.arg is not None}
            try:
                return calls[fname](*args, **kwargs)
            except (TypeError, ValueError) as exc:
                raise StaticError(f"plant {plant}: devices: {fname}(): {exc}") from None
        return _literal(n, f"plant {plant}: a part of devices")

    devices = value(node)
    if not isinstance(devices, dict) or not all(
        isinstance(d, contract.DeviceDecl) for d in devices.values()
    ):
        raise StaticError(f"plant {plant}: devices must map names to effector(...)/receptor(...)")
    return devices
