"""`plant_for(model)`: the one place a spec's `plant.model` becomes a plant class.

A model is a registered name — the built-ins below, or a name an installed package adds
through the entry-point group `redcube.plants` (`room = mylab.plants:Room`) — or
`module:Class`, resolved by the same rules as block bindings (a file beside the spec, or a
module of a package that declares itself; see `redcube.spec.bindings`). Nothing is
imported that no one declared.
"""

from __future__ import annotations

import importlib.metadata
import re
from pathlib import Path
from typing import Any

from redcube.plants.base import Plant, PlantRequest
from redcube.spec.bindings import (
    PLANTS_GROUP,
    BindingError,
    import_module,
    local_file,
    split_binding,
)
from redcube.spec.source import did_you_mean
from redcube.spec.static import StaticError, StaticPlant, names_defined, read_plant

BUILTIN = {
    "conveyor_cell": "redcube.plants.conveyor:ConveyorCellPlant",
    "scripted": "redcube.plants.scripted:ScriptedPlant",
}
"""The plants that ship with redcube, by model name."""

_FORM = re.compile(
    r"^[A-Za-z_][A-Za-z0-9_]*(?:(?:\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*)?$"
)


def plant_names() -> dict[str, str]:
    """Every registered model name with the `module:Class` it stands for."""
    names = dict(BUILTIN)
    for ep in importlib.metadata.entry_points(group=PLANTS_GROUP):
        names.setdefault(ep.name, ep.value.strip())
    return names


def plant_for(model: str, spec_dir: Path | None, *, load: bool = True) -> type[Plant]:
    """The plant class `model` names; BindingError (message and hint) when there is none.

    With `load` false, a plant in a file beside the spec is not imported: the class returned
    stands for it with what its source declares (`redcube.spec.static`), and cannot run.
    """
    if not _FORM.match(model):
        raise BindingError(
            f"plant model '{model}' is neither a plant's name nor module:Class",
            hint="e.g. conveyor_cell, scripted, or myplant:Room for myplant.py beside the spec",
        )
    names = plant_names()
    target = names.get(model)
    if target is None:
        if ":" not in model:
            hint = did_you_mean(model, names)
            raise BindingError(
                f"unknown plant model '{model}'",
                hint=hint
                or f"the plants are: {', '.join(sorted(names))}; or name your own "
                "as module:Class (a .py file beside the spec)",
            )
        target = model
    module_name, attr = split_binding(target, "myplant:Room")
    local = None if load else local_file(module_name, spec_dir, "plant")
    if local is not None:
        return _static_plant(target, module_name, attr, local)
    module = import_module(module_name, spec_dir, "plant")
    cls = getattr(module, attr, None)
    if cls is None:
        classes = [n for n, v in vars(module).items() if _is_plant(v)]
        close = did_you_mean(attr, classes)
        raise BindingError(
            f"plant '{target}' does not resolve: module '{module_name}' has no '{attr}'",
            hint=close,
        )
    if not _is_plant(cls):
        raise BindingError(
            f"'{target}' is not a plant",
            hint="a plant is a class derived from redcube.plants.Plant",
        )
    return cls


class SourcePlant(Plant):
    """A plant class read from its source, not imported: validate checks a spec against
    what it declares. `source` is what was read; it cannot run."""

    source: StaticPlant

    def __init__(self, request: PlantRequest) -> None:
        raise RuntimeError("a plant read from its source cannot run; load the spec with its code")


def _static_plant(target: str, module_name: str, attr: str, path: Path) -> type[Plant]:
    try:
        found = read_plant(path, attr)
    except KeyError:
        raise BindingError(
            f"plant '{target}' does not resolve: module '{module_name}' has no '{attr}'",
            hint=did_you_mean(attr, names_defined(path)),
        ) from None
    except StaticError as exc:
        raise BindingError(f"plant '{target}': {exc.message}", hint=exc.hint) from None
    if found is None:
        raise BindingError(
            f"'{target}' is not a plant",
            hint="a plant is a class derived from redcube.plants.Plant",
        )
    attrs: dict[str, Any] = {**found.flags, "devices": found.devices or {}, "source": found}
    return type(found.name, (SourcePlant,), attrs)


def _is_plant(obj: object) -> bool:
    """A class derived from Plant, other than the base class and the stand-in for a class
    read from its source (which are not plants one can run)."""
    return (
        isinstance(obj, type)
        and issubclass(obj, Plant)
        and obj is not Plant
        and not issubclass(obj, SourcePlant)
    )
