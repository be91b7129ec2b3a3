"""Device parameters read where the design needs them: `{device_param: PATH}`.

A pre-pass on the located document, after the instances are expanded and before the pydantic
models see it. A value written `{device_param: NAME}` or `{device_param: NAME.KEY...}` is the
value of a device parameter (a key path into it):

- in a device's `inputs` and `outputs`, of that device's own `params`;
- anywhere in a subsystem (its memory, its buffers' fields, its blocks' `params`), of the one
  device the subsystem's buffers are connected to (a virtual effector's real effector, a
  virtual receptor's real receptor); a subsystem connected to no device or to several cannot
  read one.

Where it is a field's `size`, a list gives its length (`size: {device_param: robot.joints}`:
as many as the robot's joints). So a design says a thing about the robot once — in the real
effector's parameters — and the plant, the channels, the memory and the blocks all read it;
an instance of a template bound to another device reads that device's. The value put in
keeps the locations of the device parameter (a problem with it is reported there); the place
that reads it keeps its own.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

from redcube.errors import Diagnostic, SpecError
from redcube.spec.source import LocatedDoc, did_you_mean

KEY = "device_param"
Path_ = tuple[str | int, ...]


def is_reference(value: Any) -> bool:
    """Whether a value is written `{device_param: ...}`."""
    return isinstance(value, dict) and set(value) == {KEY}


def _has_references(value: Any) -> bool:
    if is_reference(value):
        return True
    if isinstance(value, dict):
        return any(_has_references(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_references(v) for v in value)
    return False


def _items(value: Any) -> Any:
    """(key, item) of a mapping, (index, item) of a list, nothing of anything else."""
    if isinstance(value, dict):
        return value.items()
    return enumerate(value) if isinstance(value, list) else ()


class _Binder:
    def __init__(self, doc: LocatedDoc) -> None:
        self.doc = doc
        self.data = copy.deepcopy(doc.data)
        self.values = dict(doc.value_locations)
        self.keys = dict(doc.key_locations)
        self.errors: list[Diagnostic] = []
        devices = self.data.get("devices")
        self.devices: dict[str, Any] = devices if isinstance(devices, dict) else {}

    def error(self, path: Path_, message: str, hint: str | None = None) -> None:
        self.errors.append(self.doc.diag(path, message, hint=hint))

    def run(self) -> None:
        for name, device in self.devices.items():
            if isinstance(device, dict):
                for section in ("inputs", "outputs"):
                    at: Path_ = ("devices", name, section)
                    self.walk(device.get(section), at, (name,), f"device {name}")
        agents = self.data.get("agents")
        for agent_name, agent in agents.items() if isinstance(agents, dict) else ():
            subsystems = agent.get("subsystems") if isinstance(agent, dict) else None
            for sub_name, sub in subsystems.items() if isinstance(subsystems, dict) else ():
                if isinstance(sub, dict):
                    at = ("agents", agent_name, "subsystems", sub_name)
                    self.walk(sub, at, self.connected(sub), f"subsystem {sub_name}")
        self.leftovers(self.data, ())

    def connected(self, sub: dict[str, Any]) -> tuple[str, ...]:
        """The devices a subsystem's buffers name as their peers."""
        out: list[str] = []
        for section, peer in (("inputs", "from"), ("outputs", "to")):
            buffers = sub.get(section)
            for buffer in buffers.values() if isinstance(buffers, dict) else ():
                name = buffer.get(peer) if isinstance(buffer, dict) else None
                if (
                    isinstance(name, str)
                    and isinstance(self.devices.get(name), dict)
                    and name not in out
                ):
                    out.append(name)
        return tuple(out)

    def walk(self, value: Any, at: Path_, devices: tuple[str, ...], owner: str) -> None:
        for key, item in list(_items(value)):
            here = (*at, key)
            if is_reference(item):
                found = self.resolve(item[KEY], here, devices, owner, sized=key == "size")
                if found is not None:
                    value[key] = found
            else:
                self.walk(item, here, devices, owner)

    def resolve(
        self, text: Any, at: Path_, devices: tuple[str, ...], owner: str, *, sized: bool
    ) -> Any:
        where = (*at, KEY)
        if len(devices) != 1:
            self.error(
                where,
                f"{owner} reads a device parameter, but its buffers are connected to "
                + ("no device" if not devices else "the devices " + ", ".join(devices)),
                hint="device_param is read by a device's channels, or by a subsystem "
                "connected to exactly one device",
            )
            return None
        if not isinstance(text, str) or not text or any(not k for k in text.split(".")):
            self.error(where, "device_param is a parameter's name, or NAME.KEY... into it")
            return None
        device = devices[0]
        params = self.devices[device].get("params")
        source: Path_ = ("devices", device, "params")
        value: Any = params if isinstance(params, dict) else {}
        for key in text.split("."):
            if not isinstance(value, dict) or key not in value:
                known = value if isinstance(value, dict) else {}
                self.error(
                    where,
                    f"device {device} has no parameter '{text}'",
                    hint=did_you_mean(key, known)
                    or (f"its parameters there: {', '.join(known)}" if known else None),
                )
                return None
            value = value[key]
            source = (*source, key)
        if sized:
            if isinstance(value, list) and value:
                return len(value)
            if not isinstance(value, int) or isinstance(value, bool):
                self.error(
                    where,
                    f"a size is a whole number; device {device}'s '{text}' is neither one "
                    "nor a list (whose length would be the size)",
                )
                return None
        else:
            self.relocate(value, source, at)
        return copy.deepcopy(value)

    def relocate(self, value: Any, source: Path_, at: Path_) -> None:
        """The places of the value put in at `at`: those of the device parameter below it;
        `at` itself keeps its own (where the design reads the parameter)."""
        for table in (self.values, self.keys):
            for path in [p for p in table if p[: len(at)] == at and len(p) > len(at)]:
                del table[path]
        self._copy(value, source, at)

    def _copy(self, value: Any, source: Path_, at: Path_) -> None:
        for key, item in _items(value):
            for table in (self.values, self.keys):
                if (*source, key) in table:
                    table[(*at, key)] = table[(*source, key)]
            self._copy(item, (*source, key), (*at, key))

    def leftovers(self, value: Any, at: Path_) -> None:
        """A `{device_param: ...}` anywhere else is refused (in a device's params too)."""
        if is_reference(value):
            self.error(
                (*at, KEY),
                "device_param is read only in a device's inputs and outputs and in a subsystem",
            )
            return
        for key, item in _items(value):
            self.leftovers(item, (*at, key))


def bind_device_params(doc: LocatedDoc) -> LocatedDoc:
    """The document with every `{device_param: ...}` replaced by the device parameter's
    value (the same document when it has none); SpecError with every problem found."""
    if not isinstance(doc.data, dict) or not _has_references(doc.data):
        return doc
    binder = _Binder(doc)
    binder.run()
    if binder.errors:
        raise SpecError(binder.errors)
    return dataclasses.replace(
        doc, data=binder.data, value_locations=binder.values, key_locations=binder.keys
    )
