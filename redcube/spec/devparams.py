"""Device parameters read where the design needs them: `{device_param: PATH}`.

A pre-pass on the located document, after the instances are expanded and before the pydantic
models see it. A value written `{device_param: NAME}` or `{device_param: NAME.KEY...}` is the
value of a device parameter (a key path into it):

- in a device's `inputs` and `outputs`, of that device's own `params`;
- anywhere in a subsystem (its memory, its buffers' fields, its blocks' `params`), of the one
  device the subsystem's buffers are connected to (a virtual effector's real effector, a
  virtual receptor's real receptor).

A subsystem names the device instead with `{device_param: DEVICE.NAME...}`: any device of its
own agent (one its agent's subsystems' buffers are connected to), so a control subsystem,
connected to no device, reads the camera's pose (`R1.pose`) and the container's
(`E1.container.pose`). A device of another agent is refused: what an agent knows of the
world is what its own devices say. In an instance of a template, DEVICE is a device as the
template names it, and means the device the instance binds in its place
(`templates.ExpandedDoc.device_names`): `specs/two_arms.yaml`'s a2 reads E2's and R2's.

Where it is a field's `size`, a list gives its length (`size: {device_param: robot.joints}`:
as many as the robot's joints). So a design says a thing about the robot once — in the real
effector's parameters — and the plant, the channels, the memory and the blocks all read it;
an instance of a template bound to another device reads that device's. The value put in
keeps the locations of the device parameter (a problem with it is reported there); the place
that reads it keeps its own, and `LocatedDoc.device_refs` says which device parameter it is.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping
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
        self.refs: dict[Path_, tuple[str, str]] = {}
        self.reported: set[Path_] = set()  # references refused, not to be refused again
        self.errors: list[Diagnostic] = []
        devices = self.data.get("devices")
        self.devices: dict[str, Any] = devices if isinstance(devices, dict) else {}
        self.names: Mapping[Path_, Mapping[str, str | None]] = getattr(doc, "device_names", {})
        self.owners: dict[str, list[str]] = {}  # device -> the agents connected to it

    def error(self, path: Path_, message: str, hint: str | None = None) -> None:
        self.errors.append(self.doc.diag(path, message, hint=hint))

    def run(self) -> None:
        for name, device in self.devices.items():
            if isinstance(device, dict):
                for section in ("inputs", "outputs"):
                    at: Path_ = ("devices", name, section)
                    self.walk(device.get(section), at, _Reader(f"device {name}", (name,)))
        agents = self.data.get("agents")
        agents = agents if isinstance(agents, dict) else {}
        subs_of: dict[str, dict[str, Any]] = {}
        for agent_name, agent in agents.items():
            subsystems = agent.get("subsystems") if isinstance(agent, dict) else None
            subs_of[agent_name] = subsystems if isinstance(subsystems, dict) else {}
            for sub in subs_of[agent_name].values():
                for device in self.connected(sub) if isinstance(sub, dict) else ():
                    owners = self.owners.setdefault(device, [])
                    if agent_name not in owners:
                        owners.append(agent_name)
        for agent_name, subsystems in subs_of.items():
            own = tuple(d for d, owners in self.owners.items() if agent_name in owners)
            for sub_name, sub in subsystems.items():
                if isinstance(sub, dict):
                    at = ("agents", agent_name, "subsystems", sub_name)
                    reader = _Reader(
                        f"subsystem {sub_name}",
                        self.connected(sub),
                        agent_name,
                        own,
                        self.renames(at),
                    )
                    self.walk(sub, at, reader)
        self.leftovers(self.data, ())

    def renames(self, at: Path_) -> tuple[Mapping[str, str | None], ...]:
        """What the instances around a subsystem call their templates' devices, the
        innermost first."""
        found = [(len(p), m) for p, m in self.names.items() if at[: len(p)] == p]
        return tuple(m for _, m in sorted(found, key=lambda x: -x[0]))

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

    def walk(self, value: Any, at: Path_, reader: _Reader) -> None:
        for key, item in list(_items(value)):
            here = (*at, key)
            if is_reference(item):
                found = self.resolve(item[KEY], here, reader, sized=key == "size")
                if found is not None:
                    value[key] = found
                else:
                    self.reported.add(here)
            else:
                self.walk(item, here, reader)

    def resolve(self, text: Any, at: Path_, reader: _Reader, *, sized: bool) -> Any:
        where = (*at, KEY)
        if not isinstance(text, str) or not text or any(not k for k in text.split(".")):
            self.error(
                where,
                "device_param is a parameter's name, or NAME.KEY... into it"
                + (", or DEVICE.NAME... (a device of the agent)" if reader.agent else ""),
            )
            return None
        head, *rest = text.split(".")
        named = self.named_device(head, reader)
        if named is not None:
            device = self.own_device(head, named, rest, where, reader)
            if device is None:
                return None
            keys = rest
        elif len(reader.devices) != 1:
            connected = ", ".join(reader.devices)
            self.error(
                where,
                f"{reader.owner} reads a device parameter, but its buffers are connected to "
                + (f"the devices {connected}" if connected else "no device")
                + (f", and no device is named '{head}'" if rest and reader.agent else ""),
                hint=self.naming_hint(head, rest, reader),
            )
            return None
        else:
            device, keys = reader.devices[0], [head, *rest]
        value = self.lookup(device, keys, where)
        if value is _MISSING:
            return None
        source: Path_ = ("devices", device, "params", *keys)
        if sized:
            if isinstance(value, list) and value:
                return len(value)
            if not isinstance(value, int) or isinstance(value, bool):
                self.error(
                    where,
                    f"a size is a whole number; device {device}'s '{'.'.join(keys)}' is neither "
                    "one nor a list (whose length would be the size)",
                )
                return None
        else:
            self.relocate(value, source, at)
        self.refs[at] = (device, ".".join(keys))
        return copy.deepcopy(value)

    def named_device(self, head: str, reader: _Reader) -> str | None:
        """The device `head` names in DEVICE.NAME... (as the instance binds it), or None
        when it is a parameter's name (a device's channels read only their own)."""
        if reader.agent is None:
            return None
        if head not in self.devices and not any(head in m for m in reader.renames):
            return None
        device: str | None = head
        for names in reader.renames:
            if device is not None and device in names:
                device = names[device]
        return device if device is not None else ""

    def own_device(
        self, head: str, device: str, rest: list[str], where: Path_, reader: _Reader
    ) -> str | None:
        """The device of DEVICE.NAME..., or None (reported) when it is not the agent's."""
        agent = reader.agent
        if device == "":
            self.error(
                where,
                f"device {head} of the template is bound to several devices in agent {agent}",
                hint="bind each of the template's devices to one device, or name the "
                "instance's own device",
            )
            return None
        if len(reader.devices) == 1 and self.has_param(reader.devices[0], head):
            self.error(
                where,
                f"'{head}' names both device {head} and a parameter of device "
                f"{reader.devices[0]}, which {reader.owner} is connected to",
                hint=f"rename the parameter '{head}' of device {reader.devices[0]}",
            )
            return None
        shown = head if device == head else f"{head} (in agent {agent}, {device})"
        if device not in reader.own:
            owners = self.owners.get(device)
            self.error(
                where,
                f"device {shown} is not a device of agent {agent}"
                + (f": it is agent {', '.join(owners)}'s" if owners else ""),
                hint="a subsystem reads the parameters of its own agent's devices"
                + (
                    f" ({', '.join(reader.own)})"
                    if reader.own
                    else f" (agent {agent} is connected to none)"
                ),
            )
            return None
        if not rest:
            known = self.devices[device].get("params")
            names = ", ".join(known) if isinstance(known, dict) and known else ""
            self.error(
                where,
                f"device_param {head} names a device, not one of its parameters",
                hint=f"write {head}.NAME" + (f" (its parameters: {names})" if names else ""),
            )
            return None
        return device

    def has_param(self, device: str, name: str) -> bool:
        params = self.devices[device].get("params") if device in self.devices else None
        return isinstance(params, dict) and name in params

    def naming_hint(self, head: str, rest: list[str], reader: _Reader) -> str:
        """How a subsystem that is not connected to one device names the device it reads."""
        if reader.agent is None:
            return "a device's channels read its own parameters"
        close = did_you_mean(head, reader.own)
        if close:
            return f"{close} (a device of agent {reader.agent})"
        having = [d for d in reader.own if self.has_param(d, head)]
        if having:
            return "name the device: " + " or ".join(
                f"{d}.{'.'.join([head, *rest])}" for d in having
            )
        if reader.own:
            return (
                f"DEVICE.NAME reads a parameter of a device of agent {reader.agent}: "
                + ", ".join(reader.own)
            )
        return f"agent {reader.agent} is connected to no device"

    def lookup(self, device: str, keys: list[str], where: Path_) -> Any:
        """The value of device `device`'s parameter at `keys`, or _MISSING (reported)."""
        params = self.devices[device].get("params")
        value: Any = params if isinstance(params, dict) else {}
        for key in keys:
            if not isinstance(value, dict) or key not in value:
                known = value if isinstance(value, dict) else {}
                self.error(
                    where,
                    f"device {device} has no parameter '{'.'.join(keys)}'",
                    hint=did_you_mean(key, known)
                    or (f"its parameters there: {', '.join(known)}" if known else None),
                )
                return _MISSING
            value = value[key]
        return value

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
            if at not in self.reported:
                self.error(
                    (*at, KEY),
                    "device_param is read only in a device's inputs and outputs and in a subsystem",
                )
            return
        for key, item in _items(value):
            self.leftovers(item, (*at, key))


@dataclasses.dataclass(frozen=True)
class _Reader:
    """Who reads device parameters: a device's channels (no agent) or a subsystem, with
    the devices it is connected to, its agent, the agent's devices, and what the instances
    around it call their templates' devices."""

    owner: str
    devices: tuple[str, ...]
    agent: str | None = None
    own: tuple[str, ...] = ()
    renames: tuple[Mapping[str, str | None], ...] = ()


_MISSING = object()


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
        doc,
        data=binder.data,
        value_locations=binder.values,
        key_locations=binder.keys,
        device_refs=binder.refs,
    )
