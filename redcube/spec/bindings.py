"""Resolving `module:name` bindings (blocks, plants) without running anything else.

A binding may name
- a module of the `redcube` package;
- a module of an installed package that declares itself to redcube through the entry-point
  group `redcube.blocks` (a block library: the entry point's value is the module, and its
  submodules are allowed too) or `redcube.plants` (a plant: `module:Class`);
- a Python file beside the spec (`myblocks:f` is `myblocks.py` in the spec's folder,
  `pkg.mod:f` is `pkg/mod.py`). Such files may import each other by their plain names.

Any other module — `os`, `subprocess`, an installed package that did not declare itself —
is refused before it is imported, and a block must carry a `@transition_block`
declaration, so a spec cannot make redcube call an arbitrary function.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import importlib.metadata
import importlib.util
import re
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from redcube.blocks import BlockDecl, declaration
from redcube.errors import did_you_mean

_BINDING = re.compile(
    r"^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*):([A-Za-z_][A-Za-z0-9_]*)$"
)
BLOCKS_GROUP = "redcube.blocks"
PLANTS_GROUP = "redcube.plants"


class BindingError(Exception):
    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint


def split_binding(call: str, example: str) -> tuple[str, str]:
    """`module:name` split in two; BindingError when malformed or private."""
    match = _BINDING.match(call or "") if isinstance(call, str) else None
    if not match:
        raise BindingError(
            f"binding '{call}' is not of the form package.module:function", hint=f"e.g. {example}"
        )
    module_name, attr = match.groups()
    if attr.startswith("_"):
        raise BindingError(f"binding '{call}' names a private function")
    return module_name, attr


def resolve_binding(
    call: str, spec_dir: Path | None, *, load: bool = True
) -> tuple[Any, BlockDecl]:
    """The function and its block declaration for `call`; BindingError when it does not resolve.

    With `load` false, a block in a file beside the spec is not imported: its declaration is
    read from the file's source and the function is None (see `redcube.spec.static`).
    """
    module_name, attr = split_binding(call, "redcube.agents.a1.control:object_in_gripper")
    local = None if load else local_file(module_name, spec_dir, "block")
    if local is not None:
        return None, _static_block(call, module_name, attr, local)
    module = import_module(module_name, spec_dir, "block")
    if not hasattr(module, attr):
        names = [n for n, v in vars(module).items() if declaration(v) is not None]
        raise BindingError(
            f"binding '{call}' does not resolve: module '{module_name}' has no block '{attr}'",
            hint=did_you_mean(attr, names, prefix=f"{module_name}:"),
        )
    fn = getattr(module, attr)
    decl = declaration(fn)
    if decl is None or not callable(fn):
        raise BindingError(
            f"'{call}' is not a transition block",
            hint="only functions decorated with @redcube.blocks.transition_block can be bound",
        )
    return fn, decl


def local_file(module_name: str, spec_dir: Path | None, what: str) -> Path | None:
    """The file beside the spec a binding's module names, when it is one (and may be)."""
    _refuse_private(module_name, what)
    if module_name.split(".")[0] == "redcube" or _declared(module_name) or spec_dir is None:
        return None
    path = _local_path(spec_dir, module_name)
    if path is not None and _standard(module_name):
        raise BindingError(
            f"'{path.name}' beside the spec has the name of a standard Python module "
            f"('{module_name.split('.')[0]}')",
            hint="rename the file",
        )
    return path


def _refuse_private(module_name: str, what: str) -> None:
    if any(part.startswith("_") for part in module_name.split(".")):
        raise BindingError(
            f"module '{module_name}' is private: a {what} module's name may not start with '_'"
        )


def _static_block(call: str, module_name: str, attr: str, path: Path) -> BlockDecl:
    from redcube.spec.static import StaticError, names_defined, read_block

    try:
        decl = read_block(path, attr)
    except KeyError:
        raise BindingError(
            f"binding '{call}' does not resolve: module '{module_name}' has no block '{attr}'",
            hint=did_you_mean(attr, names_defined(path), prefix=f"{module_name}:"),
        ) from None
    except StaticError as exc:
        raise BindingError(f"block '{call}': {exc.message}", hint=exc.hint) from None
    if decl is None:
        raise BindingError(
            f"'{call}' is not a transition block",
            hint="only functions decorated with @redcube.blocks.transition_block can be bound",
        )
    return decl


def declared_modules() -> tuple[str, ...]:
    """Modules that installed packages declare to redcube (blocks and plants groups)."""
    found = []
    for group in (BLOCKS_GROUP, PLANTS_GROUP):
        for ep in importlib.metadata.entry_points(group=group):
            found.append(ep.value.split(":")[0].strip())
    return tuple(dict.fromkeys(found))


def _declared(module_name: str) -> bool:
    return any(module_name == m or module_name.startswith(m + ".") for m in declared_modules())


def import_module(module_name: str, spec_dir: Path | None, what: str) -> ModuleType:
    """Import a module a binding may name (see the module docstring); BindingError otherwise.

    `what` ('block', 'plant') words the messages.
    """
    _refuse_private(module_name, what)
    if module_name.split(".")[0] == "redcube" or _declared(module_name):
        return _import_installed(module_name, what)
    if spec_dir is not None:
        local = _local_path(spec_dir, module_name)
        if local is not None:
            return _import_local(module_name, local, spec_dir, what)
    raise BindingError(
        f"module '{module_name}' is not a {what} module",
        hint=f"{what}s live in the redcube package, in an installed package that declares "
        f"itself (entry points '{BLOCKS_GROUP}' or '{PLANTS_GROUP}'), or in a Python file "
        "beside the spec",
    )


def _import_installed(module_name: str, what: str) -> ModuleType:
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        parts = module_name.split(".")
        if exc.name in {".".join(parts[:i]) for i in range(1, len(parts) + 1)}:
            raise BindingError(f"binding does not resolve: no module '{module_name}'") from None
        raise BindingError(f"importing {what} module '{module_name}' failed: {exc}") from None
    except Exception as exc:  # a module being written may not import yet; say so, located
        raise BindingError(
            f"importing {what} module '{module_name}' failed: {type(exc).__name__}: {exc}"
        ) from None


def _local_path(spec_dir: Path, module_name: str) -> Path | None:
    base = spec_dir.joinpath(*module_name.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        try:
            if path.is_file():
                return path.resolve()
        except OSError as exc:  # a name longer than the file system allows
            shown = module_name if len(module_name) <= 60 else module_name[:60] + "…"
            raise BindingError(
                f"module '{shown}' cannot be a file beside the spec: {exc.strerror or exc}",
                hint="a module's name is a short Python name",
            ) from None
    return None


class _SpecDirFinder:
    """Finds top-level modules in the spec's folder before any other finder, so that the
    files beside a spec can `import` each other by their plain names. It never claims the
    name of a standard module."""

    def __init__(self) -> None:
        self.folder: Path | None = None
        self.found: set[str] = set()  # top-level names found in the folder

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> Any:
        if self.folder is None or path is not None or _standard(fullname):
            return None
        here = self.folder / fullname
        if not (here.with_suffix(".py").is_file() or here.is_dir()):
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, [str(self.folder)])
        if spec is not None:
            self.found.add(fullname)
        return spec

    def owns(self, name: str) -> bool:
        return name.split(".")[0] in self.found


_FINDER = _SpecDirFinder()


def _standard(name: str) -> bool:
    top = name.split(".")[0]
    return top in sys.stdlib_module_names or top in sys.builtin_module_names


def _use_folder(spec_dir: Path) -> None:
    """Make `spec_dir` the folder local modules come from; forget another folder's modules."""
    folder = spec_dir.resolve()
    if _FINDER not in sys.meta_path:
        sys.meta_path.insert(0, _FINDER)
    if _FINDER.folder == folder:
        return
    _FINDER.folder = folder
    for name in [n for n in sys.modules if _FINDER.owns(n)]:
        del sys.modules[name]
    _FINDER.found.clear()


def _import_local(module_name: str, path: Path, spec_dir: Path, what: str) -> ModuleType:
    if _standard(module_name):
        raise BindingError(
            f"'{path.name}' beside the spec has the name of a standard Python module "
            f"('{module_name.split('.')[0]}')",
            hint="rename the file",
        )
    _use_folder(spec_dir)
    top = module_name.split(".")[0]
    try:
        if top in sys.modules and not _FINDER.owns(top):
            # The name is taken in this process by a module from elsewhere: load the file
            # under a private name, so the binding still means the file beside the spec.
            return _load_private(module_name, path)
        return importlib.import_module(module_name)
    except BindingError:
        raise
    except Exception as exc:  # a user's module failing to import is their error, reported
        raise BindingError(f"importing {what} module '{module_name}' failed: {exc}") from None
    except SystemExit as exc:  # sys.exit() at import must not end redcube, silently
        raise BindingError(
            f"importing {what} module '{module_name}' failed: it called sys.exit({exc.code})"
        ) from None


def _load_private(module_name: str, path: Path) -> ModuleType:
    key = f"redcube_user_modules.{path.as_posix().strip('/').replace('/', '.')[:-3]}"
    if key in sys.modules:
        return sys.modules[key]
    spec = importlib.util.spec_from_file_location(key, path)
    if spec is None or spec.loader is None:
        raise BindingError(f"cannot load module {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[key] = module
    return module
