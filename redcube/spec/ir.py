"""The checked intermediate form: frozen, fully resolved, read by everything downstream.

The validator, the diagrams, the formal description and the interpreter all read these
objects; nothing downstream re-parses YAML or predicate strings. Run-time state lives
elsewhere (`redcube.runtime`), so one System can be run many times.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from redcube.blocks import BlockDecl
from redcube.errors import Location
from redcube.expr.bound import Ref
from redcube.expr.parse import Node
from redcube.spec.types import ValueType


@dataclass(frozen=True)
class Field:
    name: str
    vtype: ValueType
    init: Any = None
    symbol: str | None = None
    meaning: str | None = None
    extension: str | None = None
    location: Location | None = None
    derived: str | None = None  # e.g. "c1 step / e1_1 step" for a period_ratio initial value
    device_param: str | None = None  # e.g. "R1's pose": the initial value is that parameter


@dataclass(frozen=True)
class Buffer:
    """An input or output buffer. `peer` is the peer subsystem's name in its agent, or a
    device's name; `peer_agent` is the peer subsystem's agent (None for a device: devices
    belong to the system) and `peer_key` the peer subsystem's key in the system
    (`Subsystem.key`), the name a run speaks of it by."""

    name: str
    direction: str  # "in" | "out"
    peer: str
    peer_buffer: str | None  # None when the peer is a device
    fields: Mapping[str, Field]
    symbol: str | None = None
    meaning: str | None = None
    extension: str | None = None
    location: Location | None = None
    peer_agent: str | None = None
    peer_key: str | None = None

    def __post_init__(self) -> None:
        if self.peer_key is None and self.peer_buffer is not None:
            object.__setattr__(self, "peer_key", self.peer)

    @property
    def peer_is_device(self) -> bool:
        return self.peer_buffer is None


@dataclass(frozen=True)
class Constant:
    """A literal assigned by a transition function (`{value: ...}` in the spec)."""

    value: Any
    vtype: ValueType
    text: str


Source = Ref | Constant


@dataclass(frozen=True)
class BlockUse:
    """One block of a transition function's data-flow graph."""

    id: str
    call: str
    fn: Callable[..., Mapping[str, Any]] | None  # None when the binding did not resolve
    decl: BlockDecl | None
    inputs: Mapping[str, Ref]  # block parameter -> source
    outputs: Mapping[str, str]  # block port -> local name
    params: Mapping[str, Any]
    label: str | None = None
    latex: str | None = None
    extension: str | None = None
    location: Location | None = None
    device_params: Mapping[str, str] = field(default_factory=dict)
    """The parameters that are a device's (`{device_param: ...}`), e.g. robot -> "E1's robot"."""


@dataclass(frozen=True)
class Transition:
    """A transition function: blocks in dependency order, then the target's fields set."""

    target: str  # "memory" or an output buffer name
    blocks: tuple[BlockUse, ...]
    assigns: Mapping[str, Source]  # target field -> source
    when: Node | None = None
    when_text: str | None = None
    label: str | None = None
    extension: str | None = None
    location: Location | None = None


@dataclass(frozen=True)
class Behaviour:
    name: str
    initial: Node
    terminal: Node
    initial_text: str
    terminal_text: str
    transitions: tuple[Transition, ...]
    meaning: str | None = None
    extension: str | None = None
    location: Location | None = None
    initial_location: Location | None = None
    terminal_location: Location | None = None

    def reads_buffers(self) -> set[str]:
        """Input buffers whose fields the transition functions read (consumes freshness)."""
        out: set[str] = set()
        for tr in self.transitions:
            for block in tr.blocks:
                out |= {r.name for r in block.inputs.values() if r.kind == "input"}
            out |= {s.name for s in tr.assigns.values() if isinstance(s, Ref) and s.kind == "input"}
        return out

    def writes_memory(self) -> set[str]:
        return {f for tr in self.transitions if tr.target == "memory" for f in tr.assigns}


@dataclass(frozen=True)
class Subsystem:
    name: str
    agent: str
    kind: str  # "control" | "virtual_effector" | "virtual_receptor"
    period_ms: int
    memory: Mapping[str, Field]
    inputs: Mapping[str, Buffer]
    outputs: Mapping[str, Buffer]
    behaviours: Mapping[str, Behaviour]
    symbol: str | None = None
    meaning: str | None = None
    period_reason: str | None = None
    location: Location | None = None
    key: str = ""
    """The subsystem's name in the system, unique across agents: its own name when the
    system has one agent, `AGENT.NAME` when it has several. Everything a run reports
    (trace, report, summaries, progress, campaign tables) names subsystems by key."""

    def __post_init__(self) -> None:
        if not self.key:
            object.__setattr__(self, "key", self.name)

    @property
    def title(self) -> str:
        return {
            "control": "control subsystem",
            "virtual_effector": "virtual effector",
            "virtual_receptor": "virtual receptor",
        }[self.kind]


@dataclass(frozen=True)
class Device:
    name: str
    kind: str  # "real_effector" | "real_receptor"
    period_ms: int
    inputs: Mapping[str, Field]
    outputs: Mapping[str, Field]
    params: Mapping[str, Any]
    symbol: str | None = None
    meaning: str | None = None
    location: Location | None = None


@dataclass(frozen=True)
class Agent:
    name: str
    subsystems: Mapping[str, Subsystem]
    meaning: str | None = None

    @property
    def control(self) -> Subsystem | None:
        return next((s for s in self.subsystems.values() if s.kind == "control"), None)


@dataclass(frozen=True)
class Assumption:
    name: str
    value: float
    unit: str | None
    meaning: str | None
    travel_per_step: tuple[str, ...]


@dataclass(frozen=True)
class Plant:
    """The world the devices live in: `cls` is the plant class `model` names (None when it
    did not resolve); `implicit` when the spec names no plant and its devices run on the
    scripted plant; `deferred` names the methods of a plant read from its source that
    only a run can call (they check the spec when it starts)."""

    model: str
    scenario: str | None  # resolved path, or None
    params: Mapping[str, Any]
    cls: type | None = None
    implicit: bool = False
    deferred: str | None = None  # the plant's methods validate could not run (its code)


@dataclass(frozen=True)
class PropertySpec:
    """A property as the spec writes it; `redcube.check.props` binds its condition."""

    name: str
    kind: str  # "never" | "always"
    text: str
    meaning: str | None = None
    location: Location | None = None


@dataclass(frozen=True)
class Instance:
    """An agent (or a subsystem, named AGENT.SUBSYSTEM) written as an instance of a template
    (`redcube.spec.templates`): each parameter with its value as one line of YAML flow
    text, and whether the instance gave it (else it is the template's default); and what
    the instance's patch changed."""

    name: str
    kind: str  # "agent" | "subsystem"
    template: str
    template_location: Location
    location: Location
    values: tuple[tuple[str, str, bool], ...]
    patched: tuple[tuple[str, str], ...] = ()  # (dotted path in the body, added|replaced|removed)


@dataclass(frozen=True)
class Fact:
    """Something the checker derived or proved: about one subsystem (its key), or about the
    whole system (`subsystem` None). `str()` is the line validate prints."""

    text: str
    subsystem: str | None = None

    def __str__(self) -> str:
        return f"{self.subsystem}: {self.text}" if self.subsystem is not None else self.text


@dataclass(frozen=True)
class System:
    """A checked spec."""

    name: str
    file: str
    description: str | None
    agents: Mapping[str, Agent]
    devices: Mapping[str, Device]
    plant: Plant | None
    assumptions: Mapping[str, Assumption]
    base_step_ms: int
    facts: tuple[Fact, ...] = field(default=())
    properties: tuple[PropertySpec, ...] = field(default=())
    instances: tuple[Instance, ...] = field(default=())

    def subsystems(self) -> list[Subsystem]:
        return [s for a in self.agents.values() for s in a.subsystems.values()]

    def subsystem(self, key: str) -> Subsystem:
        """The subsystem whose key (`Subsystem.key`) is `key`."""
        for s in self.subsystems():
            if s.key == key:
                return s
        raise KeyError(key)
