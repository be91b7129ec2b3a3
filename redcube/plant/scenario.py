"""The scenario file: what the world does to the cell (belt speed, the cubes, camera faults).

A scenario is user input, so it is loaded through the project's located YAML loader and
validated by strict pydantic models: unknown keys, out-of-range numbers and inconsistent
ranges are reported with `file:line:col`. Every field has a default; the defaults are
exactly `specs/scenarios/default.yaml`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from redcube.errors import Diagnostic, SpecError
from redcube.spec.source import LocatedDoc, did_you_mean, load_yaml, validate_model

SPEED_LIMITS_MPS = (0.01, 0.2)
"""Belt speeds a scenario may ask for; the task's own range is 0.05–0.10 m/s."""
SIZE_LIMITS_M = (0.01, 0.06)
"""Cube edge lengths a scenario may ask for (the gripper opens to 0.085 m)."""
MIN_SPACING_M = 0.08
"""Consecutive cubes closer than this would overlap at spawn (largest cube 0.06 m)."""
_RANGE_LIMITS = {
    "spacing_m": (MIN_SPACING_M, 10.0),
    "size_m": SIZE_LIMITS_M,
    "yaw_deg": (-180.0, 180.0),
    "lateral_m": (-0.1, 0.1),
}


Range = tuple[float, float]
"""A closed interval written as `[min, max]`."""


def _ordered(name: str, value: Range) -> Range:
    if value[0] > value[1]:
        raise ValueError(f"{name}: min {value[0]} is greater than max {value[1]}")
    return value


def _within(name: str, values: tuple[float, ...] | list[float], lo: float, hi: float) -> None:
    for v in values:
        if not lo <= v <= hi:
            raise ValueError(f"{name}: {v} is outside the allowed range {lo}–{hi}")


class _Strict(BaseModel):
    # Numbers are numbers and finite: no text or booleans for numbers, no .inf or .nan.
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class SpeedProfile(_Strict):
    """How the belt speed varies in time (m/s). The agent is never told the speed.

    - `constant`: `value` all the time;
    - `random_walk`: a new knot every `period_s` (default 2 s), each one a Gaussian step of
      `step_mps` from the last, reflected into [min, max]; linear between knots;
    - `sine`: between min and max with period `period_s` (default 20 s);
    - `steps`: a new uniform value in [min, max] every `period_s` (default 10 s).
    Every change is ramped at no more than `accel_mps2`, as a belt drive would.
    """

    profile: Literal["constant", "random_walk", "sine", "steps"] = "random_walk"
    value: float | None = None
    min: float = 0.05
    max: float = 0.10
    period_s: float | None = Field(default=None, ge=0.1, le=3600.0)
    """At least 0.1 s: a profile changing every microsecond would make a run crawl."""
    step_mps: float = Field(default=0.01, ge=0.0, le=0.1)
    accel_mps2: float = Field(default=0.2, gt=0.0, le=5.0)

    @model_validator(mode="after")
    def _check(self) -> SpeedProfile:
        lo, hi = SPEED_LIMITS_MPS
        _within("speed", [self.min, self.max], lo, hi)
        if self.min > self.max:
            raise ValueError(f"speed: min {self.min} is greater than max {self.max}")
        if self.profile == "constant":
            if self.value is None:
                raise ValueError("speed: profile 'constant' needs 'value'")
            _within("speed value", [self.value], lo, hi)
        elif self.value is not None:
            raise ValueError(
                f"speed: 'value' only applies to profile 'constant', not '{self.profile}'"
            )
        return self

    def period(self) -> float:
        """The profile's period in seconds, with the documented per-profile default."""
        if self.period_s is not None:
            return self.period_s
        return {"random_walk": 2.0, "sine": 20.0, "steps": 10.0}.get(self.profile, 1.0)


class BeltSpec(_Strict):
    """The belt's behaviour (its geometry is in the cell configuration)."""

    speed_mps: SpeedProfile = SpeedProfile()


class CubeColor(_Strict):
    """One kind of cube: its name, its colour, whether the agent must bin it, how often."""

    name: str = Field(min_length=1)
    rgb: tuple[float, float, float]
    target: bool = False
    weight: float = Field(default=1.0, gt=0.0, le=1e6)

    @model_validator(mode="after")
    def _check(self) -> CubeColor:
        _within("rgb", self.rgb, 0.0, 1.0)
        return self


def _default_colors() -> list[CubeColor]:
    return [
        CubeColor(name="red", rgb=(0.85, 0.10, 0.10), target=True, weight=2),
        CubeColor(name="green", rgb=(0.10, 0.70, 0.20), target=False, weight=1),
        CubeColor(name="blue", rgb=(0.10, 0.25, 0.85), target=False, weight=1),
        CubeColor(name="yellow", rgb=(0.90, 0.85, 0.10), target=False, weight=1),
    ]


class CubesSpec(_Strict):
    """How cubes are drawn: spacing along the belt, size, yaw, lateral offset, colour.

    Size is either a continuous range `size_m: [min, max]` or a discrete choice
    `sizes_m: [a, b, ...]` (uniform among the listed values); give one of the two.
    """

    spacing_m: Range = (0.45, 0.70)
    size_m: Range = (0.03, 0.06)
    sizes_m: list[float] | None = None
    yaw_deg: Range = (0.0, 90.0)
    lateral_m: Range = (-0.05, 0.05)
    colors: list[CubeColor] = Field(default_factory=_default_colors, min_length=1)
    density_kgm3: float = Field(default=700.0, gt=50.0, le=3000.0)
    friction: float = Field(default=0.6, gt=0.0, le=2.0)

    @field_validator("spacing_m", "size_m", "yaw_deg", "lateral_m")
    @classmethod
    def _range(cls, value: Range, info: ValidationInfo) -> Range:
        name = str(info.field_name)
        lo, hi = _RANGE_LIMITS[name]
        _within(name, value, lo, hi)
        return _ordered(name, value)

    @field_validator("sizes_m")
    @classmethod
    def _sizes(cls, value: list[float] | None) -> list[float] | None:
        if value is not None:
            if not value:
                raise ValueError("sizes_m: the list is empty")
            _within("sizes_m", value, *SIZE_LIMITS_M)
        return value

    @field_validator("colors")
    @classmethod
    def _colors(cls, value: list[CubeColor]) -> list[CubeColor]:
        names = [c.name for c in value]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"colors: duplicate name {', '.join(dup)}")
        return value

    @model_validator(mode="after")
    def _one_size_rule(self) -> CubesSpec:
        if self.sizes_m is not None and "size_m" in self.model_fields_set:
            raise ValueError("cubes: give either 'size_m' (a range) or 'sizes_m' (a list)")
        return self

    def max_size(self) -> float:
        """The largest cube this spec can produce."""
        return max(self.sizes_m) if self.sizes_m is not None else self.size_m[1]


class CameraFaults(_Strict):
    """What goes wrong with the camera: pixel noise and lost frames."""

    noise_std: float = Field(default=0.0, ge=0.0, le=50.0)
    dropout: float = Field(default=0.0, ge=0.0, lt=1.0)


class Scenario(_Strict):
    """One run's world: seed, spawn window, belt speed profile, cube population, camera faults."""

    seed: int = Field(default=0, ge=0, lt=2**63)
    duration_s: float = Field(default=60.0, gt=0.0, le=3600.0)
    belt: BeltSpec = BeltSpec()
    cubes: CubesSpec = CubesSpec()
    camera: CameraFaults = CameraFaults()


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario file; a bad file raises SpecError with located diagnostics."""
    return load_scenario_doc(path)[0]


def load_scenario_doc(path: str | Path) -> tuple[Scenario, LocatedDoc]:
    """The scenario and its located document (to place later checks in the file)."""
    doc = load_yaml(path, what="scenario")
    try:
        return validate_model(Scenario, doc), doc
    except SpecError as exc:
        raise SpecError([_with_hint(d, doc) for d in exc.diagnostics]) from None


def cubes_reach_m(scenario: Scenario) -> float:
    """How far from the belt's centre line a cube can reach: the largest lateral offset
    plus half the diagonal of the largest cube (it may lie at any yaw)."""
    spec = scenario.cubes
    return max(abs(v) for v in spec.lateral_m) + spec.max_size() * 0.7072


def _with_hint(diag: Diagnostic, doc: LocatedDoc) -> Diagnostic:
    """Add a 'did you mean' hint to an unknown-key diagnostic that has none."""
    if diag.hint or not diag.message.startswith("unknown key"):
        return diag
    for path, loc in doc.key_locations.items():
        if loc == diag.location:
            allowed = _fields_at(path[:-1])
            hint = did_you_mean(str(path[-1]), allowed)
            if hint is None and allowed:
                hint = f"allowed keys: {', '.join(sorted(allowed))}"
            return Diagnostic(diag.location, diag.message, diag.severity, hint)
    return diag


def _fields_at(path: tuple[str | int, ...]) -> list[str]:
    """The keys the scenario models allow at a mapping path (list indices are skipped)."""
    model: type[BaseModel] | None = Scenario
    nested = {("cubes", "colors"): CubeColor}
    names = [p for p in path if isinstance(p, str)]
    for i, name in enumerate(names):
        if model is None:
            return []
        key = tuple(names[: i + 1])
        field = model.model_fields.get(name)
        if key in nested:
            model = nested[key]
        elif (
            field is not None
            and isinstance(field.annotation, type)
            and issubclass(field.annotation, BaseModel)
        ):
            model = field.annotation
        else:
            model = None
    return list(model.model_fields) if model is not None else []
