"""The scenario file: what the world does to the cell (belt speed, the cubes, camera faults,
the faults of the world).

A scenario is user input, so it is loaded through the project's located YAML loader and
validated by strict pydantic models: unknown keys, out-of-range numbers and inconsistent
ranges are reported with `file:line:col`. Every field has a default; the defaults are
exactly `specs/scenarios/default.yaml`. What a `faults` entry means as a whole (a rate that
would fault the world all the time, a duration or a time beyond the run) is checked by
`fault_problems`, located by `load_scenario_doc`, with a hint.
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


MAX_FAULT_RATE_PER_MIN = 60.0
"""At most one fault of a kind a second on average."""
MAX_FAULTED_SHARE = 0.5
"""A kind that lasts may be active at most half of the time on average (rate × mean duration):
more and the world is faulted, not the run."""
MAX_FAULT_TIMES = 1000
JERK_LIMIT_MPS = SPEED_LIMITS_MPS[1]
KNOCK_LIMIT_M = 0.2


def _range_or_number(value: object) -> object:
    """A plain number `x` stands for the range `[x, x]`."""
    if isinstance(value, (bool, str)):
        raise ValueError(f"expected a number or a range [min, max], got {value!r}")
    if isinstance(value, (int, float)):
        return (value, value)
    if isinstance(value, list):  # strict validation takes a tuple here, not a list
        return tuple(value)
    return value


class _Timed(_Strict):
    """When a fault happens: at the listed times (`at`, s) or at random (`rate_per_min`, a
    Poisson process over the spawn window, from the run's seed). Give exactly one."""

    at: list[float] | None = Field(default=None, max_length=MAX_FAULT_TIMES)
    rate_per_min: float | None = Field(default=None, gt=0.0, le=MAX_FAULT_RATE_PER_MIN)

    @field_validator("at")
    @classmethod
    def _times(cls, value: list[float] | None) -> list[float] | None:
        if value is not None:
            _within("at", value, 0.0, 3600.0)
        return value

    def ranges(self) -> dict[str, Range]:
        """This kind's ranges by field name (durations, magnitudes)."""
        return {}


class _Lasting(_Timed):
    duration_s: Range = (1.0, 1.0)
    """How long each one lasts (s): a range [min, max] drawn uniformly, or one number."""

    _duration = field_validator("duration_s", mode="before")(_range_or_number)

    @field_validator("duration_s")
    @classmethod
    def _check_duration(cls, value: Range) -> Range:
        _within("duration_s", value, 0.001, 3600.0)
        return _ordered("duration_s", value)

    def ranges(self) -> dict[str, Range]:
        return {"duration_s": self.duration_s}


class CameraBlackout(_Lasting):
    """The camera gives black frames for `duration_s`."""

    duration_s: Range = (1.0, 2.0)


class FrameFreeze(_Lasting):
    """The camera gives its last frame again, unchanged, for `duration_s`."""

    duration_s: Range = (0.3, 1.0)


class BeltStop(_Lasting):
    """The belt stops dead for `duration_s`, then runs on at its profile's speed."""

    duration_s: Range = (2.0, 4.0)


class BeltJerk(_Lasting):
    """The belt's speed changes at once by `speed_change_mps` for `duration_s` (the result
    is kept between 0 and the highest speed a scenario may ask for)."""

    duration_s: Range = (0.2, 0.5)
    speed_change_mps: Range = (-0.05, 0.05)

    _change = field_validator("speed_change_mps", mode="before")(_range_or_number)

    @field_validator("speed_change_mps")
    @classmethod
    def _check_change(cls, value: Range) -> Range:
        _within("speed_change_mps", value, -JERK_LIMIT_MPS, JERK_LIMIT_MPS)
        return _ordered("speed_change_mps", value)

    def ranges(self) -> dict[str, Range]:
        return {"duration_s": self.duration_s, "speed_change_mps": self.speed_change_mps}


class GripperSlip(_Timed):
    """The cube in the gripper slips out and falls: the first cube held at or after the
    fault's time, once it has been held for `after_s`."""

    after_s: Range = (0.1, 0.3)

    _after = field_validator("after_s", mode="before")(_range_or_number)

    @field_validator("after_s")
    @classmethod
    def _check_after(cls, value: Range) -> Range:
        _within("after_s", value, 0.0, 60.0)
        return _ordered("after_s", value)

    def ranges(self) -> dict[str, Range]:
        return {"after_s": self.after_s}


class CubeKnock(_Timed):
    """A cube riding the belt is pushed sideways by about `distance_m` (never off the belt)."""

    distance_m: Range = (0.01, 0.04)

    _distance = field_validator("distance_m", mode="before")(_range_or_number)

    @field_validator("distance_m")
    @classmethod
    def _check_distance(cls, value: Range) -> Range:
        _within("distance_m", value, 0.001, KNOCK_LIMIT_M)
        return _ordered("distance_m", value)

    def ranges(self) -> dict[str, Range]:
        return {"distance_m": self.distance_m}


class FaultsSpec(_Strict):
    """The faults of the world, each kind at given times or at a random rate (none by
    default). See docs/plant.md, "Faults"."""

    camera_blackout: CameraBlackout | None = None
    frame_freeze: FrameFreeze | None = None
    gripper_slip: GripperSlip | None = None
    belt_stop: BeltStop | None = None
    belt_jerk: BeltJerk | None = None
    cube_knock: CubeKnock | None = None

    def kinds(self) -> list[tuple[str, _Timed]]:
        """The kinds given, in the order above (the order their events are drawn in)."""
        out = []
        for name in FAULT_KINDS:
            value = getattr(self, name)
            if value is not None:
                out.append((name, value))
        return out


FAULT_KINDS = (
    "camera_blackout",
    "frame_freeze",
    "gripper_slip",
    "belt_stop",
    "belt_jerk",
    "cube_knock",
)


class Scenario(_Strict):
    """One run's world: seed, spawn window, belt speed profile, cube population, camera
    faults, the faults of the world."""

    seed: int = Field(default=0, ge=0, lt=2**63)
    duration_s: float = Field(default=60.0, gt=0.0, le=3600.0)
    belt: BeltSpec = BeltSpec()
    cubes: CubesSpec = CubesSpec()
    camera: CameraFaults = CameraFaults()
    faults: FaultsSpec = FaultsSpec()


FaultProblem = tuple[tuple[str | int, ...], str, str]
"""Where in the scenario (a path), what is wrong, and a hint."""


def fault_problems(scenario: Scenario) -> list[FaultProblem]:
    """What the faults section means that cannot be: each as (path, message, hint)."""
    out: list[FaultProblem] = []
    run = scenario.duration_s
    for name, kind in scenario.faults.kinds():
        at = ("faults", name)
        if (kind.at is None) == (kind.rate_per_min is None):
            out.append((at, f"{name}: give either 'at' (times in s) or 'rate_per_min'",
                        "'at: [12.5, 40]' for given times, 'rate_per_min: 1' for random ones"))
            continue
        for i, t in enumerate(kind.at or ()):
            if t > run:
                out.append(((*at, "at", i), f"{name}: time {t} s is after the spawn window "
                            f"(duration_s {run} s)",
                            "faults happen while cubes are spawned: give times up to duration_s"))
        duration = kind.ranges().get("duration_s")
        if duration is not None and duration[1] > run:
            out.append(((*at, "duration_s"), f"{name}: a duration of {duration[1]} s is longer "
                        f"than the run's spawn window ({run} s)",
                        "make it shorter than the scenario's duration_s"))
        if duration is not None and kind.rate_per_min is not None:
            share = kind.rate_per_min / 60.0 * (duration[0] + duration[1]) / 2
            if share > MAX_FAULTED_SHARE:
                out.append(((*at, "rate_per_min"), f"{name}: {kind.rate_per_min:g} a minute, "
                            f"{(duration[0] + duration[1]) / 2:g} s each on average, keep the "
                            f"world faulted {share:.0%} of the time (at most "
                            f"{MAX_FAULTED_SHARE:.0%})",
                            "lower rate_per_min or duration_s"))
    return out


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario file; a bad file raises SpecError with located diagnostics."""
    return load_scenario_doc(path)[0]


def load_scenario_doc(path: str | Path) -> tuple[Scenario, LocatedDoc]:
    """The scenario and its located document (to place later checks in the file)."""
    doc = load_yaml(path, what="scenario")
    try:
        scenario = validate_model(Scenario, doc)
    except SpecError as exc:
        raise SpecError([_with_hint(d, doc) for d in exc.diagnostics]) from None
    problems = fault_problems(scenario)
    if problems:
        raise SpecError([doc.diag(where, text, hint=hint) for where, text, hint in problems])
    return scenario, doc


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
    nested: dict[tuple[str, ...], type[BaseModel]] = {("cubes", "colors"): CubeColor}
    nested.update({("faults", k): FaultsSpec.model_fields[k].annotation.__args__[0]  # type: ignore[union-attr]
                   for k in FAULT_KINDS})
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
