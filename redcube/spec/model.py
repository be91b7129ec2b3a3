"""The spec format (version 1) as pydantic models: the shape of the YAML, nothing resolved.

These models refuse unknown keys and check what one node can check alone (kinds, positive
periods, well-formed names). Everything that needs more than one node — references between
buffers, bindings, types across a data flow, the FSM proofs — is `redcube.spec.build` and
`redcube.spec.check`, which turn these models into the frozen intermediate form.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    field_validator,
    model_validator,
)

from redcube.spec.types import FIELD_KINDS, field_details_problem

IDENT = r"^[A-Za-z_][A-Za-z0-9_]*$"
Ident = Annotated[str, StringConstraints(pattern=IDENT)]
PeriodName = Annotated[
    str, StringConstraints(pattern=r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)?$")
]
"""A subsystem or device named for its time step: NAME, or AGENT.SUBSYSTEM."""
if TYPE_CHECKING:
    FieldKind = str
else:
    FieldKind = Literal[FIELD_KINDS]
"""The value types a field may declare: those of the registry (`redcube.spec.types`)."""

MAX_PERIOD_MS = 3_600_000
"""The longest time step: an hour."""
MAX_VECTOR = 4096
"""The longest vector a field may declare."""
MAX_IMAGE_SIDE = 8192
"""The largest image height or width."""
MAX_ENUM_VALUES = 256


class _Strict(BaseModel):
    # strict: a number is a number (`period_ms: "10"` or `true` is refused, not converted)
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True, strict=True)


class FieldModel(_Strict):
    """A typed field of memory, of a buffer, or of a device port."""

    type: FieldKind = Field(description="value type")
    unit: str | None = Field(None, description="physical unit, e.g. m, rad, m/s")
    size: int | None = Field(None, gt=0, le=MAX_VECTOR, description="vector length (vector only)")
    values: list[Ident] | None = Field(
        None, max_length=MAX_ENUM_VALUES, description="the enum's values (enum only)"
    )
    shape: list[Annotated[int, Field(gt=0, le=MAX_IMAGE_SIDE)]] | None = Field(
        None, description="image H, W, 3"
    )
    init: Any = Field(None, description="initial value (memory); {period_ratio: [a, b]} for ints")
    symbol: str | None = Field(None, description="LaTeX symbol for the formal description")
    meaning: str | None = Field(None, description="what the field means, in words")
    extension: str | None = Field(None, description="why this field extends the seed's model")

    @model_validator(mode="after")
    def _details_fit_kind(self) -> FieldModel:
        problem = field_details_problem(
            self.type, self.size, self.values, self.shape, self.init is not None, self.unit
        )
        if problem is not None:
            raise ValueError(problem)
        return self


class InputBufferModel(_Strict):
    """An input buffer, filled from a peer: 'subsystem.buffer' of the agent, or a device."""

    from_: str = Field(alias="from", description="peer: SUBSYSTEM.BUFFER or DEVICE")
    fields: dict[Ident, FieldModel] | None = Field(
        None, description="the fields; inherited from the peer when omitted"
    )
    symbol: str | None = None
    meaning: str | None = None
    extension: str | None = None


class OutputBufferModel(_Strict):
    """An output buffer, copied to its peer on commit: 'subsystem.buffer' or a device."""

    to: str = Field(description="peer: SUBSYSTEM.BUFFER or DEVICE")
    fields: dict[Ident, FieldModel] | None = Field(
        None, description="the fields; inherited from the peer when omitted"
    )
    symbol: str | None = None
    meaning: str | None = None
    extension: str | None = None


class BlockModel(_Strict):
    """One block of a data-flow graph: a bound transition block with its wiring."""

    id: Ident | None = Field(
        None, description="unique in the behaviour; default: the function name"
    )
    call: str = Field(description="module:function of a @transition_block")
    in_: dict[Ident, str] | None = Field(
        None,
        alias="in",
        description="block parameter -> name read (memory, BUFFER.FIELD, block result)",
    )
    out: dict[Ident, Ident] | None = Field(None, description="block result -> local name")
    params: dict[Ident, Any] | None = Field(None, description="constant parameters")
    label: str | None = Field(None, description="short text for the diagrams")
    latex: str | None = Field(None, description="the block's formula (overrides the block's own)")
    extension: str | None = None


class LiteralValue(_Strict):
    value: Any


class TransitionModel(_Strict):
    """A transition function: a data-flow graph that produces one target (memory or a buffer)."""

    target: Ident = Field(description="'memory' or an output buffer")
    when: str | bool | None = Field(None, description="write only when this condition holds")
    blocks: list[BlockModel] = Field(default_factory=list)
    set: dict[Ident, str | LiteralValue] = Field(
        default_factory=dict, description="target field -> name or {value: literal}"
    )
    label: str | None = None
    extension: str | None = None


class BehaviourModel(_Strict):
    """A state of the subsystem's FSM."""

    initial: str | bool = Field(description="initial condition: selects the behaviour")
    terminal: str | bool = Field(description="terminal condition: ends it")
    transitions: list[TransitionModel] = Field(default_factory=list)
    meaning: str | None = None
    extension: str | None = None


class SubsystemModel(_Strict):
    kind: Literal["control", "virtual_effector", "virtual_receptor"]
    period_ms: int = Field(gt=0, le=MAX_PERIOD_MS, description="time step in integer milliseconds")
    period_reason: str | None = Field(None, description="why this time step")
    symbol: str | None = None
    meaning: str | None = None
    memory: dict[Ident, FieldModel] = Field(default_factory=dict)
    inputs: dict[Ident, InputBufferModel] = Field(default_factory=dict)
    outputs: dict[Ident, OutputBufferModel] = Field(default_factory=dict)
    behaviours: dict[Ident, BehaviourModel] = Field(min_length=1)


class AgentModel(_Strict):
    meaning: str | None = None
    subsystems: dict[Ident, SubsystemModel] = Field(min_length=1)


class DeviceModel(_Strict):
    """A real effector or real receptor of the plant."""

    kind: Literal["real_effector", "real_receptor"]
    period_ms: int = Field(gt=0, le=MAX_PERIOD_MS)
    symbol: str | None = None
    meaning: str | None = None
    inputs: dict[Ident, FieldModel] = Field(default_factory=dict, description="what it takes")
    outputs: dict[Ident, FieldModel] = Field(default_factory=dict, description="what it gives")
    params: dict[Ident, Any] = Field(default_factory=dict)


PLANT_MODEL = r"^[A-Za-z_][A-Za-z0-9_]*(?:(?:\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*)?$"
PlantName = Annotated[str, StringConstraints(pattern=PLANT_MODEL)]


class PlantModel(_Strict):
    model: str = Field(
        description="the world: conveyor_cell, scripted, a registered name, or module:Class"
    )
    scenario: str | None = Field(None, description="scenario file, relative to the spec")
    params: dict[Ident, Any] = Field(default_factory=dict)


class AssumptionModel(_Strict):
    value: float = Field(description="the figure (finite, |value| at most 1e9)")
    unit: str | None = None
    meaning: str | None = None
    travel_per_step: list[PeriodName] = Field(
        default_factory=list,
        description="subsystems (AGENT.SUBSYSTEM with several agents) or devices whose "
        "per-step travel at this speed is derived",
    )


class PropertyModel(_Strict):
    """A safety property of the whole system, which `redcube check` decides."""

    never: str | bool | None = Field(None, description="a condition no run ever reaches")
    always: str | bool | None = Field(None, description="a condition every state satisfies")
    meaning: str | None = Field(None, description="what the property means, in words")

    @model_validator(mode="after")
    def _one_kind(self) -> PropertyModel:
        if (self.never is None) == (self.always is None):
            raise ValueError("a property has exactly one of 'never' and 'always'")
        return self


class SpecModel(_Strict):
    """A whole system: agents, the real devices and the plant they act in."""

    redcube: Literal[1] = Field(description="spec format version")

    @field_validator("redcube", mode="before")
    @classmethod
    def _version_is_a_number(cls, value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError("the format version is the number 1, not a boolean")
        return value

    name: Ident
    description: str | None = None
    assumptions: dict[Ident, AssumptionModel] = Field(default_factory=dict)
    plant: PlantModel | None = None
    devices: dict[Ident, DeviceModel] = Field(default_factory=dict)
    agents: dict[Ident, AgentModel] = Field(min_length=1)
    properties: dict[Ident, PropertyModel] = Field(
        default_factory=dict, description="safety properties, decided by redcube check"
    )
