"""Plants: the worlds a spec's real effectors and receptors live in.

`Plant` is the contract (see `redcube.plants.base`); `plant_for(model)` finds the class a
spec's `plant.model` names. Built in: `conveyor_cell` (the PyBullet red-cube cell) and
`scripted` (receptor outputs from timelines, effector inputs recorded). Installed packages
add theirs through the entry-point group `redcube.plants`; a spec may also name its own as
`module:Class` in a `.py` file beside it. docs/plants.md tells how to write one.
"""

from redcube.plants.base import (
    REAL_EFFECTOR,
    REAL_RECEPTOR,
    Body,
    DeviceDecl,
    Plant,
    PlantRequest,
    Problem,
    SpecDevice,
    channel,
    effector,
    receptor,
)
from redcube.plants.registry import BUILTIN, plant_for, plant_names
from redcube.spec.source import did_you_mean

__all__ = [
    "BUILTIN",
    "REAL_EFFECTOR",
    "REAL_RECEPTOR",
    "Body",
    "DeviceDecl",
    "Plant",
    "PlantRequest",
    "Problem",
    "SpecDevice",
    "channel",
    "did_you_mean",
    "effector",
    "receptor",
    "plant_for",
    "plant_names",
]
