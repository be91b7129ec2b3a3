"""A variant made concrete: the overridden spec checked as `validate` checks a file, and the
overridden scenario written where a plant can read it.

Both the plan (before any job starts) and each job (in its worker) go through here, so a
job runs exactly the spec and scenario that were checked.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import yaml

from redcube.campaign.overrides import Override, apply_data
from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec import ir
from redcube.spec.source import load_yaml


@contextmanager
def scenario_file(
    system: ir.System, path: Path | None, changes: Sequence[Override]
) -> Iterator[Path | None]:
    """The scenario file a run reads: `path` (None: the spec's own) as it is, or, with
    scenario overrides, a changed copy in a temporary folder (removed afterwards).

    Problems of the changed copy are reported against the original file and the options,
    since the copy is gone by the time anyone reads the message.
    """
    if not changes:
        yield path
        return
    base = path if path is not None else _own(system)
    data: Any = {}
    if base is not None:
        data = load_yaml(base, what="scenario").data
    changed = apply_data(data, changes, "scenario")
    if base is not None and system.plant is not None and system.plant.model == "scripted":
        _absolute_csv(changed, base.resolve().parent)
    with tempfile.TemporaryDirectory(prefix="redcube-scenario-") as folder:
        name = base.name if base is not None else "scenario.yaml"
        copy = Path(folder) / name
        copy.write_text(yaml.safe_dump(changed, sort_keys=False), encoding="utf-8")
        try:
            yield copy
        except SpecError as exc:
            raise SpecError(_relocated(exc.diagnostics, copy, base, changes)) from None


def _own(system: ir.System) -> Path | None:
    if system.plant is None or not system.plant.scenario:
        return None
    return Path(system.plant.scenario)


def _absolute_csv(data: Any, folder: Path) -> None:
    """A scripted scenario names its CSV files relative to itself; the copy lives elsewhere."""
    devices = data.get("devices") if isinstance(data, dict) else None
    for channels in (devices or {}).values() if isinstance(devices, dict) else ():
        for timeline in (channels or {}).values() if isinstance(channels, dict) else ():
            csv = timeline.get("csv") if isinstance(timeline, dict) else None
            if isinstance(csv, dict) and isinstance(csv.get("file"), str):
                if not os.path.isabs(csv["file"]):
                    csv["file"] = str(folder / csv["file"])


def _relocated(
    diagnostics: Sequence[Diagnostic], copy: Path, base: Path | None, changes: Sequence[Override]
) -> list[Diagnostic]:
    options = ", ".join(o.option for o in changes)
    name = f"{base if base is not None else 'the scenario'} with {options}"
    out = []
    for d in diagnostics:
        if Path(d.location.file) == copy:
            d = Diagnostic(Location(name), d.message, d.severity, d.hint)
        out.append(d)
    return out
