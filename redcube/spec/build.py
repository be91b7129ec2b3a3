"""From the pydantic models to the checked intermediate form, collecting every problem.

The builder never stops at the first mistake: a bad field, buffer, block or condition is
reported and left out, and the rest is still built, so `validate` lists every error and the
diagram commands can still draw the valid parts of a broken spec.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from redcube.blocks import size_from_params
from redcube.errors import LINE_BREAK, Diagnostic, Location
from redcube.expr.bound import Ref, Scope, bind
from redcube.expr.parse import ExprError, Name, New, Node, parse_predicate, walk
from redcube.spec import ir
from redcube.spec.bindings import BindingError, resolve_binding
from redcube.spec.model import (
    BehaviourModel,
    BlockModel,
    DeviceModel,
    FieldModel,
    InputBufferModel,
    LiteralValue,
    OutputBufferModel,
    SpecModel,
    SubsystemModel,
    TransitionModel,
)
from redcube.spec.source import LocatedDoc, did_you_mean
from redcube.spec.types import ValueType, accepts, initial, literal

P = tuple[str | int, ...]


class Builder:
    """Builds one System from a validated SpecModel and its located document."""

    def __init__(self, model: SpecModel, doc: LocatedDoc, *, load_code: bool = False) -> None:
        self.model = model
        self.doc = doc
        self.load_code = load_code  # import the files beside the spec (only to run it)
        self.diagnostics: list[Diagnostic] = []
        self.broken: set[tuple[str, str]] = set()  # (subsystem key, buffer) already reported
        self.multi = len(model.agents) > 1
        self.spec_dir = (
            Path(doc.file).resolve().parent if doc.file and not doc.file.startswith("<") else None
        )

    # -- reporting ---------------------------------------------------------------------
    def error(self, path: P, message: str, hint: str | None = None, *, key: bool = False) -> None:
        self.diagnostics.append(self.doc.diag(path, message, key=key, hint=hint))

    def warn(self, path: P, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(self.doc.diag(path, message, hint=hint, severity="warning"))

    def expr_location(self, path: P, col: int, source: str) -> Location:
        """Where character `col` of the condition `source` (the scalar at `path`) is in the file.

        YAML may fold a condition over several lines or quote it, but keeps its non-blank
        characters in order, so the place is found by counting those from the scalar's start.
        """
        col, source = self.doc.as_written(path, col, source)  # before a template's values
        base = self.doc.locate(path)
        lines = LINE_BREAK.split(self.doc.text_of(base.file))
        if not 0 < base.line <= len(lines):
            return base
        row, c = base.line - 1, base.col - 1
        first = lines[row][c : c + 1]
        if first in ("|", ">"):
            row, c = row + 1, 0  # a block scalar starts on the next line
        elif first in ("'", '"'):
            c += 1
        wanted, total = _nonblank(source[:col]), _nonblank(source)
        if total == 0:
            return base
        target = min(wanted, total - 1)  # which non-blank character to find, from 0
        seen = 0
        while row < len(lines):
            line = lines[row]
            while c < len(line):
                if not line[c].isspace():
                    if seen == target:
                        after = 1 if wanted >= total else 0  # past the end: just after it
                        # replace keeps what an instance's location adds (templates.py)
                        return dataclasses.replace(base, line=row + 1, col=c + 1 + after)
                    seen += 1
                c += 1
            row, c = row + 1, 0
        return base

    def expr_error(self, path: P, exc: ExprError, source: str) -> None:
        location = self.expr_location(path, exc.col, source)
        self.diagnostics.append(Diagnostic(location, exc.message, hint=exc.hint))

    # -- whole system ------------------------------------------------------------------
    def key(self, agent: str, name: str) -> str:
        """A subsystem's name in the system (`ir.Subsystem.key`): its own name when the
        system has one agent, AGENT.NAME when it has several."""
        return f"{agent}.{name}" if self.multi else name

    def build(self) -> ir.System:
        devices = {n: self.device(n, d) for n, d in self.model.devices.items()}
        periods = {n: d.period_ms for n, d in devices.items()}
        # Subsystem names are per agent: the builder keys subsystems by (agent, name).
        raw: dict[tuple[str, str], SubsystemModel] = {}
        for agent_name, agent in self.model.agents.items():
            if agent_name in devices:
                self.error(
                    ("agents", agent_name),
                    f"agent '{agent_name}' has the name of a device",
                    key=True,
                    hint="rename the agent or the device: a run names agents and devices "
                    "side by side",
                )
            for sub_name, sub in agent.subsystems.items():
                if sub_name in devices:
                    self.error(
                        ("agents", agent_name, "subsystems", sub_name),
                        f"name '{sub_name}' is used twice",
                        key=True,
                        hint=f"'{sub_name}' is a device; a subsystem and a device need "
                        "different names",
                    )
                    continue
                raw[(agent_name, sub_name)] = sub
                periods[self.key(agent_name, sub_name)] = sub.period_ms
        self.periods = periods
        self.devices = devices
        self.raw = raw
        agents = {}
        for agent_name in self.model.agents:
            self.check_agent_kinds(agent_name)
            subs = {
                n: self.subsystem(agent_name, n, s) for (a, n), s in raw.items() if a == agent_name
            }
            agents[agent_name] = ir.Agent(agent_name, subs, self.model.agents[agent_name].meaning)
        self.check_device_owners(agents)
        base = math.gcd(*periods.values()) if periods else 1
        self.base_step_ms = base
        return ir.System(
            name=self.model.name,
            file=self.doc.file,
            description=self.model.description,
            agents=agents,
            devices=devices,
            plant=self.plant(),
            assumptions=self.assumptions(),
            base_step_ms=base,
            properties=self.properties(),
        )

    def properties(self) -> tuple[ir.PropertySpec, ...]:
        out = []
        for name, p in self.model.properties.items():
            kind = "never" if p.never is not None else "always"
            value = p.never if p.never is not None else p.always
            text = condition_text(value)
            where = self.doc.locate(("properties", name, kind))
            out.append(ir.PropertySpec(name, kind, text, p.meaning, where))
        return tuple(out)

    def check_agent_kinds(self, agent_name: str) -> None:
        subs = self.model.agents[agent_name].subsystems
        controls = [n for n, s in subs.items() if s.kind == "control"]
        path: P = ("agents", agent_name, "subsystems")
        if not controls:
            self.error(
                path,
                f"agent '{agent_name}' has no control subsystem",
                key=True,
                hint="an agent has exactly one subsystem of kind 'control'",
            )
        for extra in controls[1:]:
            self.error(
                path + (extra, "kind"),
                f"agent '{agent_name}' must have exactly one control subsystem; "
                f"'{extra}' is a second one (after '{controls[0]}')",
                hint="make it a virtual effector or receptor, or split it into another agent: "
                "control subsystems of different agents exchange data through inter-agent "
                "buffers (peer AGENT.SUBSYSTEM.BUFFER)",
            )

    def check_device_owners(self, agents: Mapping[str, ir.Agent]) -> None:
        """A device belongs to one agent: only subsystems of that agent bind it."""
        owner: dict[str, tuple[str, str]] = {}  # device -> (agent, 'KEY.BUFFER') first binding
        for agent_name, agent in agents.items():
            reported: set[str] = set()
            for sub in agent.subsystems.values():
                for buf in [*sub.inputs.values(), *sub.outputs.values()]:
                    if not buf.peer_is_device:
                        continue
                    first = owner.setdefault(buf.peer, (agent_name, f"{sub.key}.{buf.name}"))
                    if first[0] == agent_name or buf.peer in reported:
                        continue
                    reported.add(buf.peer)
                    side, end = ("inputs", "from") if buf.direction == "in" else ("outputs", "to")
                    self.error(
                        ("agents", agent_name, "subsystems", sub.name, side, buf.name, end),
                        f"device '{buf.peer}' is bound by agent '{first[0]}' already "
                        f"(by {first[1]})",
                        hint="a device belongs to one agent: bind it from that agent's virtual "
                        "effector or receptor, and pass what other agents need through the "
                        "control subsystems' inter-agent buffers",
                    )

    def plant(self) -> ir.Plant | None:
        """The plant the spec names, checked against its devices (see redcube.plants).

        A spec with devices and no `plant` runs them on the scripted plant, every receptor
        channel at its type's default.
        """
        plant = self.model.plant
        if plant is None:
            if not self.devices:
                return None
            return self.checked_plant(ir.Plant("scripted", None, {}, implicit=True))
        scenario = None
        if plant.scenario is not None:
            scenario = self.scenario_path(plant.scenario)
        return self.checked_plant(ir.Plant(plant.model, scenario, dict(plant.params)))

    def scenario_path(self, text: str) -> str | None:
        """The scenario file the spec names: a .yaml file in the spec's folder or below it
        (a spec cannot make redcube read, or quote, any other file)."""
        base = (self.spec_dir or Path.cwd()).resolve()
        where = ("plant", "scenario")
        if not text.endswith((".yaml", ".yml")):
            self.error(where, f"scenario file '{text[:80]}' is not a .yaml file")
            return None
        try:
            path = (base / text).resolve()
            inside = path.is_relative_to(base)
            found = inside and path.is_file()
        except (OSError, ValueError, RuntimeError) as exc:  # a NUL byte, a symlink loop
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            self.error(where, f"scenario path is not usable: {reason[:200]}")
            return None
        if not inside:
            self.error(
                where,
                "the scenario file must lie in the spec's folder or below it",
                hint="copy it beside the spec, or give it with redcube run --scenario",
            )
            return None
        if not found:
            self.error(where, f"scenario file '{text}' not found", hint=f"looked for {path}")
            return None
        return str(path)

    def checked_plant(self, plant: ir.Plant) -> ir.Plant:
        from redcube.plants.base import PlantRequest, spec_devices
        from redcube.plants.checking import check_plant_use
        from redcube.plants.registry import SourcePlant, plant_for

        try:
            cls = plant_for(plant.model, self.spec_dir, load=self.load_code)
        except BindingError as exc:
            self.error(("plant", "model"), exc.message, exc.hint)
            return plant
        if plant.scenario is not None and not cls.accepts_scenario:
            self.error(
                ("plant", "scenario"),
                f"plant '{plant.model}' reads no scenario file",
                hint="remove 'scenario'",
            )
        request = PlantRequest(
            params=plant.params,
            devices=spec_devices(self.devices),
            scenario=Path(plant.scenario) if plant.scenario else None,
            base_step_ms=self.base_step_ms,
            spec_file=self.doc.file,
        )
        deferred = None
        if issubclass(cls, SourcePlant):  # read from its source: its code checks at run time
            methods = cls.source.code_methods
            deferred = ", ".join(f"{m}()" for m in methods) if methods else None
            if cls.source.devices is None:
                return dataclasses.replace(plant, cls=cls, deferred=deferred)
        for problem in check_plant_use(cls, plant.model, request):
            if isinstance(problem, Diagnostic):
                self.diagnostics.append(problem)
            else:
                self.error(problem.path, problem.message, problem.hint, key=problem.key)
        return dataclasses.replace(plant, cls=cls, deferred=deferred)

    def finite(self, path: P, value: Any) -> bool:
        """Whether every number in `value` is finite; else the first that is not is reported.

        An assumption's figure and a block's parameters must be finite numbers (a plant's
        parameters are the plant's to check)."""
        if isinstance(value, float) and not math.isfinite(value):
            self.error(
                path,
                f"{path[-1]}: {value} is not a finite number",
                hint="a spec's numbers are finite: .inf and .nan are refused",
            )
            return False
        if isinstance(value, dict):
            return all(self.finite(path + (k,), v) for k, v in value.items())
        if isinstance(value, list):
            return all(self.finite(path + (i,), v) for i, v in enumerate(value))
        return True

    def assumptions(self) -> dict[str, ir.Assumption]:
        out = {}
        for name, a in self.model.assumptions.items():
            where = ("assumptions", name, "value")
            if self.finite(where, a.value) and abs(a.value) > 1e9:
                self.error(where, f"value: {a.value:g} is out of range (at most 1e9 in size)")
            travel = []
            for i, sub in enumerate(a.travel_per_step):
                found = self.period_name(sub, None, ("assumptions", name, "travel_per_step", i))
                if found is not None:
                    travel.append(found)
            out[name] = ir.Assumption(name, a.value, a.unit, a.meaning, tuple(travel))
        return out

    def period_name(self, text: str, agent: str | None, path: P) -> str | None:
        """The key of the subsystem, or the device, that `text` names where a time step is
        read (period_ratio, travel_per_step); None after reporting. In a system of several
        agents a subsystem is AGENT.NAME; a bare NAME is a subsystem of `agent` (the field's
        own agent), or else the one subsystem of the system that has that name."""
        if text in self.periods:
            return text
        if self.multi and "." not in text:
            if agent is not None and (agent, text) in self.raw:
                return self.key(agent, text)
            owners = [a for (a, n) in self.raw if n == text]
            if len(owners) == 1:
                return self.key(owners[0], text)
            if owners:
                self.error(
                    path,
                    f"'{text}' is a subsystem of agents {', '.join(owners)}: say which",
                    hint=f"write {' or '.join(self.key(a, text) for a in owners)}",
                )
                return None
        hint = did_you_mean(text, list(self.periods))
        if hint is None and self.multi:
            hint = "a subsystem of a system of several agents is named AGENT.SUBSYSTEM"
        self.error(path, f"unknown subsystem '{text}'", hint=hint)
        return None

    # -- fields and devices ------------------------------------------------------------
    def vtype(self, fm: FieldModel) -> ValueType:
        return ValueType(
            fm.type,
            unit=fm.unit,
            size=fm.size,
            values=tuple(fm.values or ()),
            shape=tuple(fm.shape) if fm.shape else None,
        )

    def field(
        self, name: str, fm: FieldModel, path: P, *, memory: bool = False, agent: str | None = None
    ) -> ir.Field:
        vtype = self.vtype(fm)
        init = None
        derived = None
        if memory:
            init, derived = self.initial_value(vtype, fm.init, path + ("init",), agent)
        elif fm.init is not None:
            self.error(
                path + ("init",),
                "only memory fields have an initial value",
                hint="a buffer or a device channel starts empty; remove 'init'",
                key=True,
            )
        return ir.Field(
            name,
            vtype,
            init,
            fm.symbol,
            fm.meaning,
            fm.extension,
            self.doc.locate(path, key=True),
            derived,
            self.device_param(path + ("init",)) if memory else None,
        )

    def device_param(self, path: P) -> str | None:
        """"R1's pose" where the value at `path` is that device parameter, else None."""
        found = self.doc.device_refs.get(tuple(path))
        return f"{found[0]}'s {found[1]}" if found is not None else None

    def initial_value(
        self, vtype: ValueType, data: Any, path: P, agent: str | None = None
    ) -> tuple[Any, str | None]:
        """A memory field's initial value, and how it is derived (a period_ratio) or None."""
        if isinstance(data, dict) and set(data) == {"period_ratio"}:
            return self.period_ratio(vtype, data["period_ratio"], path + ("period_ratio",), agent)
        if data is None:
            return default_value(vtype), None
        try:
            return literal(vtype, data), None
        except ValueError as exc:
            self.error(path, f"initial value: {exc}")
            return default_value(vtype), None

    def period_ratio(
        self, vtype: ValueType, names: Any, path: P, agent: str | None
    ) -> tuple[Any, str | None]:
        if vtype.kind != "int":
            self.error(path, "period_ratio gives an integer; the field must be int")
            return default_value(vtype), None
        if not (
            isinstance(names, list) and len(names) == 2 and all(isinstance(n, str) for n in names)
        ):
            self.error(path, "period_ratio takes two subsystem names: [slower, faster]")
            return 0, None
        keys = []
        for i, n in enumerate(names):
            found = self.period_name(n, agent, path + (i,))
            if found is None:
                return 0, None
            keys.append(found)
        a, b = self.periods[keys[0]], self.periods[keys[1]]
        derived = " / ".join(f"{k} step" for k in keys)
        if a % b:
            self.error(
                path,
                f"{keys[0]}'s step ({a} ms) / {keys[1]}'s step ({b} ms) is not a whole number",
                hint="choose time steps whose ratio is an integer",
            )
            return 0, derived
        return a // b, derived

    def device(self, name: str, d: DeviceModel) -> ir.Device:
        path = ("devices", name)
        inputs = {f: self.field(f, fm, path + ("inputs", f)) for f, fm in d.inputs.items()}
        outputs = {f: self.field(f, fm, path + ("outputs", f)) for f, fm in d.outputs.items()}
        if d.kind == "real_receptor" and inputs:
            self.error(
                path + ("inputs",), "a real receptor takes no inputs; it only gives what it senses"
            )
        return ir.Device(
            name,
            d.kind,
            d.period_ms,
            inputs,
            outputs,
            dict(d.params),
            d.symbol,
            d.meaning,
            self.doc.locate(path, key=True),
        )

    # -- subsystems and buffers --------------------------------------------------------
    def subsystem(self, agent: str, name: str, s: SubsystemModel) -> ir.Subsystem:
        path: P = ("agents", agent, "subsystems", name)
        memory = {
            f: self.field(f, fm, path + ("memory", f), memory=True, agent=agent)
            for f, fm in s.memory.items()
        }
        inputs = {
            b: buf
            for b in s.inputs
            if (buf := self.buffer(agent, name, b, "in", path + ("inputs", b))) is not None
        }
        outputs = {
            b: buf
            for b in s.outputs
            if (buf := self.buffer(agent, name, b, "out", path + ("outputs", b))) is not None
        }
        for builtin in sorted(set(memory) & {"t", "steps"}):
            self.error(
                path + ("memory", builtin),
                f"'{builtin}' is a built-in name of conditions and blocks "
                f"({'the time' if builtin == 't' else 'the steps of the active behaviour'})",
                hint="give the memory field another name",
                key=True,
            )
        clash = set(memory) & (set(inputs) | set(outputs))
        for c in sorted(clash):
            self.error(
                path + ("memory", c), f"'{c}' names both a memory field and a buffer", key=True
            )
        shell = ir.Subsystem(
            name,
            agent,
            s.kind,
            s.period_ms,
            memory,
            inputs,
            outputs,
            {},
            s.symbol,
            s.meaning,
            s.period_reason,
            self.doc.locate(path, key=True),
            key=self.key(agent, name),
        )
        behaviours = {}
        for bname, bm in s.behaviours.items():
            behaviour = BehaviourBuilder(
                self, shell, bname, bm, path + ("behaviours", bname)
            ).build()
            if behaviour is not None:
                behaviours[bname] = behaviour
        return ir.Subsystem(
            name,
            agent,
            s.kind,
            s.period_ms,
            memory,
            inputs,
            outputs,
            behaviours,
            s.symbol,
            s.meaning,
            s.period_reason,
            shell.location,
            key=shell.key,
        )

    def buffer(self, agent: str, sub: str, name: str, direction: str, path: P) -> ir.Buffer | None:
        s = self.raw[(agent, sub)]
        key = self.key(agent, sub)
        bm: InputBufferModel | OutputBufferModel
        if direction == "in":
            bm = s.inputs[name]
            peer_text = bm.from_
        else:
            bm = s.outputs[name]
            peer_text = bm.to
        peer_key = "from" if direction == "in" else "to"
        peer_fields = self.peer_fields(agent, sub, name, direction, peer_text, path + (peer_key,))
        if peer_fields is None:
            self.broken.add((key, name))
            return None
        peer_agent, peer, peer_buffer = split_peer(agent, peer_text)
        own = {f: self.field(f, fm, path + ("fields", f)) for f, fm in (bm.fields or {}).items()}
        if bm.fields is None:
            if peer_fields == "undeclared" and direction == "out":
                self.broken.add((key, name))  # reported once, by the input buffer at the other end
                return None
            if peer_fields == "undeclared":
                self.error(
                    path,
                    f"buffer '{name}' declares no fields and neither does its peer '{peer_text}'",
                    hint="declare 'fields' on one side of the connection",
                )
                self.broken.add((key, name))
                return None
            fields = peer_fields
        else:
            fields = own
            if isinstance(peer_fields, dict) and (direction == "in" or peer_buffer is None):
                # Both ends declare fields: compare them once, at the input buffer.
                self.compare_fields(own, peer_fields, peer_text, path)
        return ir.Buffer(
            name,
            direction,
            peer,
            peer_buffer,
            fields,
            bm.symbol,
            bm.meaning,
            bm.extension,
            self.doc.locate(path, key=True),
            peer_agent=peer_agent,
            peer_key=None if peer_agent is None else self.key(peer_agent, peer),
        )

    def compare_fields(
        self, own: Mapping[str, ir.Field], peer: Mapping[str, ir.Field], peer_text: str, path: P
    ) -> None:
        for f in sorted(set(own) | set(peer)):
            if f not in peer:
                self.error(
                    path + ("fields", f),
                    f"field '{f}' is not in the peer '{peer_text}'",
                    key=True,
                    hint=did_you_mean(f, peer)
                    or f"'{peer_text}' has: {', '.join(peer) or 'no fields'}",
                )
            elif f not in own:
                self.error(
                    path + ("fields",), f"field '{f}' of the peer '{peer_text}' is missing here"
                )
            elif own[f].vtype != peer[f].vtype:
                self.error(
                    path + ("fields", f),
                    f"field '{f}' is {own[f].vtype} here but {peer[f].vtype} in '{peer_text}'",
                    key=True,
                )

    def agent_subs(self, agent: str) -> list[str]:
        return [n for (a, n) in self.raw if a == agent]

    def peer_subsystem(self, agent: str, peer_text: str, path: P) -> tuple[str, str, str] | None:
        """(agent, subsystem, buffer) that SUBSYSTEM.BUFFER or AGENT.SUBSYSTEM.BUFFER, written
        in `agent`, names; None after reporting what is wrong with it."""
        parts = peer_text.split(".")
        if len(parts) > 3 or not all(parts):
            self.error(
                path,
                f"peer '{peer_text}' is not SUBSYSTEM.BUFFER, AGENT.SUBSYSTEM.BUFFER or DEVICE",
            )
            return None
        if len(parts) == 3:
            peer_agent, peer, peer_buffer = parts
            if peer_agent == agent:
                self.error(
                    path,
                    f"'{peer_agent}' is this buffer's own agent",
                    hint=f"write {peer}.{peer_buffer}: a buffer of the same agent is named "
                    "SUBSYSTEM.BUFFER, one of another agent AGENT.SUBSYSTEM.BUFFER",
                )
                return None
            if peer_agent not in self.model.agents:
                hint: str | None = (
                    "this spec has one agent: a buffer of the same agent is SUBSYSTEM.BUFFER"
                )
                if self.multi:
                    others = ", ".join(a for a in self.model.agents if a != agent)
                    hint = did_you_mean(peer_agent, self.model.agents) or f"the agents: {others}"
                self.error(path, f"unknown agent '{peer_agent}'", hint=hint)
                return None
            if (peer_agent, peer) not in self.raw:
                subs = self.agent_subs(peer_agent)
                self.error(
                    path,
                    f"agent '{peer_agent}' has no subsystem '{peer}'",
                    hint=did_you_mean(peer, subs) or f"its subsystems: {', '.join(subs)}",
                )
                return None
            return peer_agent, peer, peer_buffer
        peer, peer_buffer = parts
        if (agent, peer) not in self.raw:
            owners = [a for (a, n) in self.raw if n == peer and a != agent]
            hint = did_you_mean(peer, self.agent_subs(agent))
            if hint is None and owners:
                hint = (
                    f"'{peer}' is a subsystem of agent '{owners[0]}': "
                    f"write {owners[0]}.{peer}.{peer_buffer}"
                )
            elif hint is None and peer in self.model.agents:
                hint = f"'{peer}' is an agent: a buffer of another agent is AGENT.SUBSYSTEM.BUFFER"
            self.error(
                path,
                f"unknown subsystem '{peer}'" + (" in this agent" if owners else ""),
                hint=hint,
            )
            return None
        return agent, peer, peer_buffer

    def peer_fields(
        self, agent: str, sub: str, name: str, direction: str, peer_text: str, path: P
    ) -> dict[str, ir.Field] | Literal["undeclared"] | None:
        """The peer's declared fields ('undeclared' when it has none); None after an error."""
        kind = self.raw[(agent, sub)].kind
        if "." not in peer_text:
            return self.device_peer(agent, kind, direction, peer_text, path)
        found = self.peer_subsystem(agent, peer_text, path)
        if found is None:
            return None
        peer_agent, peer, peer_buffer = found
        across = peer_agent != agent
        me = f"{agent}.{sub}.{name}" if across else f"{sub}.{name}"  # how the peer names us
        shown = f"{peer_agent}.{peer}" if across else peer
        if not across and peer == sub:
            self.error(
                path,
                "a buffer cannot connect a subsystem to itself",
                hint=self.other_agents_buffer(agent, peer, peer_buffer, direction),
            )
            return None
        peer_model = self.raw[(peer_agent, peer)]
        others = peer_model.outputs if direction == "in" else peer_model.inputs

        def back_of(b: InputBufferModel | OutputBufferModel) -> str:
            return b.to if isinstance(b, OutputBufferModel) else b.from_

        names_me = peer_buffer in others and back_of(others[peer_buffer]) == me
        if not across and kind != "control" and peer_model.kind != "control":
            reported_there = direction == "out" and names_me
            if not reported_there:  # else the input buffer at the other end reports it, once
                self.error(
                    path,
                    "virtual effectors and receptors exchange data only with their "
                    "control subsystem",
                )
            return None
        if across and (kind != "control" or peer_model.kind != "control"):
            # Reported once: by the end that is not a control subsystem (the input buffer
            # when neither is), or here when the other end does not name this buffer.
            if kind != "control":
                reported_there = direction == "out" and names_me and peer_model.kind != "control"
                if not reported_there:
                    self.error(
                        path,
                        f"a {kind.replace('_', ' ')} exchanges data only inside its agent: "
                        "only control subsystems have buffers to other agents",
                        hint=f"connect it to the control subsystem of agent '{agent}', and give "
                        f"that one the buffer to agent '{peer_agent}'",
                    )
            elif not names_me:
                self.error(
                    path,
                    f"'{shown}' is a {peer_model.kind.replace('_', ' ')} of agent "
                    f"'{peer_agent}': only control subsystems have buffers to other agents",
                    hint="virtual effectors and receptors stay private to their agent: connect "
                    f"to the control subsystem of agent '{peer_agent}'",
                )
            return None
        side = "output" if direction == "in" else "input"
        if peer_buffer not in others:
            self.error(
                path,
                f"'{shown}' has no {side} buffer '{peer_buffer}'",
                hint=did_you_mean(peer_buffer, others)
                or (
                    None
                    if across
                    else self.other_agents_buffer(agent, peer, peer_buffer, direction)
                ),
            )
            return None
        back = others[peer_buffer]
        back_text = back_of(back)
        if back_text != me and not self.names_buffer(peer_agent, back_text, direction):
            return None  # the peer's own reference is wrong; it is reported there
        if back_text != me:
            self.error(
                path,
                f"'{peer_text}' is connected to '{back_text}', not to '{me}'",
                hint=f"a buffer has one peer: set its '{'to' if direction == 'in' else 'from'}' to "
                f"{me}, or give '{shown}' another buffer for '{me}'",
            )
            return None
        if back.fields is None:
            return "undeclared"
        peer_path: P = (
            "agents",
            peer_agent,
            "subsystems",
            peer,
            "outputs" if direction == "in" else "inputs",
            peer_buffer,
        )
        return {f: self.field(f, fm, peer_path + ("fields", f)) for f, fm in back.fields.items()}

    def other_agents_buffer(self, agent: str, peer: str, buf: str, direction: str) -> str | None:
        """A hint for SUBSYSTEM.BUFFER that names, in its own agent, what only another
        agent's subsystem of that name has: the qualified form."""
        for (a, n), s in self.raw.items():
            if a != agent and n == peer and buf in (s.outputs if direction == "in" else s.inputs):
                return f"agent '{a}' has {peer}.{buf}: another agent's buffer is {a}.{peer}.{buf}"
        return None

    def names_buffer(self, agent: str, text: str, direction: str) -> bool:
        """Whether a peer's own reference `text`, written in `agent`, names something that
        exists (a device, or a buffer on the side it needs of a subsystem it may name); when
        not, that peer reports it."""
        if "." not in text:
            return text in self.devices
        parts = text.split(".")
        if len(parts) == 2:
            found: tuple[str, ...] = (agent, *parts)
        elif len(parts) == 3 and parts[0] != agent and parts[0] in self.model.agents:
            found = tuple(parts)
        else:
            return False
        s = self.raw.get((found[0], found[1]))
        if s is None:
            return False
        return found[2] in (s.inputs if direction == "in" else s.outputs)

    def device_peer(
        self, agent: str, kind: str, direction: str, device: str, path: P
    ) -> dict[str, ir.Field] | None:
        if device not in self.devices:
            self.error(
                path,
                f"unknown peer '{device}'",
                hint=did_you_mean(device, list(self.devices) + self.agent_subs(agent))
                or "a peer is SUBSYSTEM.BUFFER, AGENT.SUBSYSTEM.BUFFER or a device name",
            )
            return None
        d = self.devices[device]
        wanted = {"real_effector": "virtual_effector", "real_receptor": "virtual_receptor"}[d.kind]
        if kind != wanted:
            self.error(
                path,
                f"{d.kind.replace('_', ' ')} '{device}' can be reached only by a "
                f"{wanted.replace('_', ' ')}, not by a {kind.replace('_', ' ')}",
            )
            return None
        fields = d.outputs if direction == "in" else d.inputs
        if not fields:
            self.error(
                path, f"device '{device}' has no {'outputs' if direction == 'in' else 'inputs'}"
            )
            return None
        return dict(fields)


def split_peer(agent: str, text: str) -> tuple[str | None, str, str | None]:
    """(agent, subsystem, buffer) of a well-formed peer written in `agent`; (None, DEVICE,
    None) for a device."""
    parts = text.split(".")
    if len(parts) == 1:
        return None, text, None
    if len(parts) == 2:
        return agent, parts[0], parts[1]
    return parts[0], parts[1], parts[2]


def condition_text(value: str | bool | None) -> str:
    """A condition as text: YAML reads `initial: true` as a boolean, the language writes it
    `true`."""
    return ("true" if value else "false") if isinstance(value, bool) else str(value)


def _nonblank(text: str) -> int:
    return sum(1 for ch in text if not ch.isspace())


def buffers_named(node: Node) -> list[str]:
    """Names used as buffers in an unbound predicate: `x` in new(x) and in x.field."""
    out = []
    for n in walk(node):
        if isinstance(n, New):
            out.append(n.buffer)
        elif isinstance(n, Name) and n.field:
            out.append(n.name)
    return out


def default_value(vtype: ValueType) -> Any:
    """A memory field's value without `init`: its type's (the registry's)."""
    return initial(vtype)


class BehaviourBuilder:
    """Builds one behaviour: its conditions and its transition functions' data flow."""

    def __init__(
        self, b: Builder, sub: ir.Subsystem, name: str, model: BehaviourModel, path: P
    ) -> None:
        self.b, self.sub, self.name, self.model, self.path = b, sub, name, model, path
        self.locals: dict[str, ValueType] = {}
        self.local_origin: dict[str, str] = {}
        self.block_ids: set[str] = set()
        self.incomplete = False
        self.ok = True

    def scope(self) -> Scope:
        return Scope(
            memory={n: f.vtype for n, f in self.sub.memory.items()},
            inputs={
                n: {f: fld.vtype for f, fld in buf.fields.items()}
                for n, buf in self.sub.inputs.items()
            },
            locals=dict(self.locals),
        )

    def condition(self, text: str | bool, path: P) -> Node | None:
        source = condition_text(text)
        parsed = None
        try:
            parsed = parse_predicate(source)
            return bind(parsed, self.scope())
        except ExprError as exc:
            self.ok = False
            if self.incomplete and exc.message.startswith("unknown name"):
                return None  # a block that did not resolve would have defined it
            if parsed is not None and self.broken_inputs() & set(buffers_named(parsed)):
                return None  # it reads a buffer whose own error is reported
            self.b.expr_error(path, exc, source)
            return None

    def broken_inputs(self) -> set[str]:
        return {b for s, b in self.b.broken if s == self.sub.key}

    def build(self) -> ir.Behaviour | None:
        m = self.model
        initial = self.condition(m.initial, self.path + ("initial",))
        terminal_scope_ok = self.condition(m.terminal, self.path + ("terminal",))
        transitions = []
        targets: set[str] = set()
        for i, tm in enumerate(m.transitions):
            tr = self.transition(tm, self.path + ("transitions", i), targets)
            if tr is not None:
                transitions.append(tr)
        if initial is None or terminal_scope_ok is None or not self.ok:
            return None

        return ir.Behaviour(
            self.name,
            initial,
            terminal_scope_ok,
            condition_text(m.initial),
            condition_text(m.terminal),
            tuple(transitions),
            m.meaning,
            m.extension,
            self.b.doc.locate(self.path, key=True),
            self.b.doc.locate(self.path + ("initial",)),
            self.b.doc.locate(self.path + ("terminal",)),
        )

    def target_fields(self, target: str, path: P) -> Mapping[str, ir.Field] | None:
        if target == "memory":
            return self.sub.memory
        if target in self.sub.outputs:
            return self.sub.outputs[target].fields
        if (self.sub.key, target) in self.b.broken:
            return None  # the buffer's own error is reported
        self.b.error(
            path,
            f"unknown target '{target}': expected 'memory' or an output buffer",
            hint=did_you_mean(target, ["memory", *self.sub.outputs]),
        )
        return None

    def transition(self, tm: TransitionModel, path: P, targets: set[str]) -> ir.Transition | None:
        fields = self.target_fields(tm.target, path + ("target",))
        if tm.target in targets and tm.target != "memory":
            self.b.error(
                path + ("target",),
                f"'{tm.target}' already has a transition function in this behaviour",
            )
            self.ok = False
        targets.add(tm.target)
        blocks = [self.block(bm, path + ("blocks", i)) for i, bm in enumerate(tm.blocks)]
        when = None
        if tm.when is not None:
            when = self.condition(tm.when, path + ("when",))
        if fields is None:
            self.ok = False
            return None
        assigns = self.assigns(tm, fields, path)
        resolved = [bl for bl in blocks if bl is not None]
        if len(resolved) < len(blocks) or assigns is None:
            self.ok = False
            return None
        when_text = None if tm.when is None else condition_text(tm.when)
        return ir.Transition(
            tm.target,
            tuple(resolved),
            assigns,
            when,
            when_text,
            tm.label,
            tm.extension,
            self.b.doc.locate(path),
        )

    def assigns(
        self, tm: TransitionModel, fields: Mapping[str, ir.Field], path: P
    ) -> dict[str, ir.Source] | None:
        out: dict[str, ir.Source] = {}
        ok = True
        for fname, source in tm.set.items():
            spath = path + ("set", fname)
            if fname not in fields:
                self.b.error(
                    spath,
                    f"'{tm.target}' has no field '{fname}'",
                    key=True,
                    hint=did_you_mean(fname, fields)
                    or f"its fields: {', '.join(fields) or 'none'}",
                )
                ok = False
                continue
            ftype = fields[fname].vtype
            if isinstance(source, LiteralValue):
                try:
                    value = literal(ftype, source.value)
                except ValueError as exc:
                    self.b.error(spath + ("value",), f"{fname}: {exc}")
                    ok = False
                    continue
                out[fname] = ir.Constant(value, ftype, str(source.value))
                continue
            ref = self.reference(source, spath, ftype, f"field '{fname}'")
            if ref is None:
                ok = False
                continue
            out[fname] = ref
        if tm.target != "memory":
            missing = [f for f in fields if f not in tm.set]
            if missing:
                self.b.error(
                    path + ("set",),
                    f"transition to '{tm.target}' does not set {', '.join(missing)}",
                    hint="an output buffer is sent whole: set every field",
                )
                ok = False
        return out if ok else None

    def reference(self, text: str, path: P, expected: ValueType, what: str) -> Ref | None:
        name, _, fld = text.strip().partition(".")
        if name in self.broken_inputs():
            return None  # the buffer's own error is reported
        try:
            ref = self.scope().resolve(name, fld or None, 0)
        except ExprError as exc:
            if self.incomplete and not fld:
                return Ref("local", name, None, ValueType("any"))
            later = self.local_origin.get(name)
            hint = exc.hint if later is None else None
            self.b.error(path, exc.message, hint=hint)
            return None
        if not accepts(expected, ref.vtype):
            self.b.error(path, f"{what} is {expected} but '{text}' is {ref.vtype}")
            return None
        return ref

    def defined(self, name: str) -> bool:
        """Whether a bare name resolves (or may, after a block that did not resolve)."""
        try:
            self.scope().resolve(name, None, 0)
        except ExprError:
            return self.incomplete
        return True

    def block(self, bm: BlockModel, path: P) -> ir.BlockUse | None:
        try:
            fn, decl = resolve_binding(bm.call, self.b.spec_dir, load=self.b.load_code)
        except BindingError as exc:
            self.b.error(path + ("call",), exc.message, hint=exc.hint)
            self.incomplete = True
            for local in (bm.out or {}).values():
                self.locals[local] = ValueType("any")
            return None
        block_id = bm.id or decl.name
        if block_id in self.block_ids:
            self.b.error(
                path,
                f"block id '{block_id}' is used twice in behaviour '{self.name}'",
                hint="give one of them an 'id'",
            )
        self.block_ids.add(block_id)
        params = self.block_params(bm, decl, path)
        if params is not None and decl.sized:
            decl = self.sized(bm, decl, params, path)
        inputs = self.block_inputs(bm, decl, path)
        outputs = self.block_outputs(bm, decl, path, block_id)
        if inputs is None or params is None or outputs is None:
            return None
        return ir.BlockUse(
            block_id,
            bm.call,
            fn,
            decl,
            inputs,
            outputs,
            params,
            bm.label,
            bm.latex or decl.latex,
            bm.extension,
            self.b.doc.locate(path),
            {
                k: found
                for k in params
                if (found := self.b.device_param(path + ("params", k))) is not None
            },
        )

    def sized(self, bm: BlockModel, decl: Any, params: Mapping[str, Any], path: P) -> Any:
        """The block's declaration for this use: each port sized by a parameter
        ('vector[robot.joints]') given the length this use's parameters say."""
        ports: dict[str, dict[str, ValueType]] = {
            "reads": dict(decl.reads),
            "writes": dict(decl.writes),
        }
        for port, size_path in decl.sized.items():
            size = size_from_params(size_path, params)
            if isinstance(size, str):
                where = path + ("params", size_path.split(".")[0])
                self.b.error(
                    where if size_path.split(".")[0] in (bm.params or {}) else path + ("call",),
                    f"block '{bm.call}': port '{port}' is a vector[{size_path}], but {size}",
                )
                continue
            for table in ports.values():
                if port in table:
                    table[port] = dataclasses.replace(table[port], size=size)
        return dataclasses.replace(decl, reads=ports["reads"], writes=ports["writes"])

    def no_undeclared(
        self,
        bm: BlockModel,
        path: P,
        key: str,
        given: Mapping[str, Any],
        declared: Mapping[str, Any],
        verb: str,
        listing: str,
    ) -> bool:
        """Report every name under `key` that the block does not declare; True when none."""
        ok = True
        for extra in sorted(set(given) - set(declared)):
            self.b.error(
                path + (key, extra),
                f"block '{bm.call}' {verb} '{extra}'",
                key=True,
                hint=did_you_mean(extra, declared)
                or (f"{listing}: {', '.join(declared)}" if declared else "it takes none"),
            )
            ok = False
        return ok

    def block_inputs(self, bm: BlockModel, decl: Any, path: P) -> dict[str, Ref] | None:
        wiring = dict(bm.in_ or {})
        ok = self.no_undeclared(bm, path, "in", wiring, decl.reads, "reads no", "it reads")
        inputs = {}
        for port, ptype in decl.reads.items():
            if port not in wiring and not self.defined(port):
                self.b.error(
                    path + ("call",),
                    f"block '{bm.call}' reads '{port}', which nothing defines "
                    "(no memory field or earlier block result has that name)",
                    hint=f"wire it: in: {{{port}: NAME}}"
                    + (f"; {close}" if (close := did_you_mean(port, self.scope().names())) else ""),
                )
                ok = False
                continue
            source = wiring.get(port, port)
            where = path + ("in", port) if port in wiring else path + ("call",)
            ref = self.reference(source, where, ptype, f"input '{port}' of {decl.name}")
            if ref is None:
                ok = False
            else:
                inputs[port] = ref
        return inputs if ok else None

    def block_params(self, bm: BlockModel, decl: Any, path: P) -> dict[str, Any] | None:
        import inspect

        given = dict(bm.params or {})
        ok = self.no_undeclared(
            bm, path, "params", given, decl.params, "has no parameter", "its parameters"
        )
        ok = self.b.finite(path + ("params",), bm.params or {}) and ok
        for name, default in decl.params.items():
            if name not in given:
                if default is inspect.Parameter.empty:
                    self.b.error(path, f"block '{bm.call}' needs parameter '{name}'")
                    ok = False
                else:
                    given[name] = default
        return given if ok else None

    def block_outputs(
        self, bm: BlockModel, decl: Any, path: P, block_id: str
    ) -> dict[str, str] | None:
        renames = dict(bm.out or {})
        ok = self.no_undeclared(bm, path, "out", renames, decl.writes, "writes no", "it writes")
        outputs = {}
        for port, ptype in decl.writes.items():
            local = renames.get(port, port)
            if local in self.locals and not self.incomplete:
                self.b.error(
                    path + ("out",),
                    f"'{local}' is already produced by block '{self.local_origin.get(local, '?')}'",
                    hint="rename one output with 'out'",
                )
                ok = False
            if local in self.sub.inputs:
                self.b.error(
                    path + ("out",), f"block result '{local}' has the name of an input buffer"
                )
                ok = False
            self.locals[local] = ptype
            self.local_origin[local] = block_id
            outputs[port] = local
        return outputs if ok else None
