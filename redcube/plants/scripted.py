"""The scripted plant: a world that is not simulated, only told.

Each real receptor's output channels (and a real effector's, when it reports back) follow
timelines written in the scenario file; every command to a real effector is recorded, as
a timeline of the changes of each input channel, for the report. It serves a spec whose
world cannot be simulated (a traffic light: the pedestrians are not modelled, their
presses are listed) and testing a controller against recorded data (a CSV file).

The scenario file (paths relative to it):

    seed: 3             # the seed when --seed is not given (default 0)
    duration_s: 45      # how long a run lasts when --duration is not given
    devices:
      B1:
        pressed:        # one output channel, one timeline kind:
          steps: [{t: 2.0, value: true}, {t: 2.2, value: false}]
          initial: false
      S1:
        temp: {constant: 21.5}
        # {pulse: {period_s: 10, width_s: 0.2, start_s: 1.0, high: true, low: false}}
        # {csv: {file: temps.csv, time: t, column: temp, interpolate: hold | linear}}
        # {random: {min: 18.0, max: 22.0, every_s: 1.0}}  (bool: p; enum: values)

A channel without a timeline gives its type's default: 0.0, 0, false, the first enum
value, a zero vector, the identity pose, a black image of the declared shape. Values are
read as the channel's type (`redcube.spec.types.literal`); every problem is reported at
its `file:line:col`, a bad CSV cell in the CSV file.

Time is kept in whole milliseconds; a timeline's times are rounded to the microsecond, so
a step written at `t: 2.2` takes effect at exactly 2200 ms. Random timelines draw from one
`numpy.random.default_rng(seed)`, spawned into one stream per output channel of the spec
in sorted (device, channel) order, and draw in fixed chunks in time order: the values
depend on the seed and the scenario only, never on when or how often a device is sensed.
"""

from __future__ import annotations

import bisect
import copy
import json
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from redcube.errors import LINE_BREAK, Diagnostic, Location, SnapshotError, SpecError
from redcube.plants.base import (
    REAL_EFFECTOR,
    DeviceDecl,
    Plant,
    PlantRequest,
    Problem,
    SpecDevice,
)
from redcube.runtime.values import copy_value, to_json
from redcube.spec.source import LocatedDoc, did_you_mean, load_yaml, validate_model
from redcube.spec.types import REGISTRY, ValueType, literal
from redcube.spec.types import default as type_default

MAX_STEPS = 100_000
"""Steps one timeline may list (the YAML loader's own node limit comes first)."""
MAX_TIME_S = 1e6
"""The latest time a timeline may name (about 11.6 days)."""
MIN_EVERY_S = 0.001
"""The shortest interval between random draws: the plant's clock counts milliseconds."""
MAX_CSV_BYTES = 20 * 1024 * 1024
MAX_CSV_ROWS = 1_000_000
MAX_CSV_ERRORS = 10
"""Bad cells reported per CSV column before the rest of the file is skipped."""
RANDOM_CHUNK = 256
"""Random values are drawn this many at a time, always in time order."""
TIMELINE_KINDS = ("steps", "constant", "pulse", "csv", "random")
CSV_KINDS = tuple(name for name, kind in REGISTRY.items() if kind.scalar)
RANDOM_KEYS = {"float": ("min", "max"), "int": ("min", "max"), "bool": ("p",), "enum": ("values",)}
"""The keys a random timeline takes, by channel kind (besides every_s)."""

Path_ = tuple[str | int, ...]
Channel = tuple[str, str]


# -- the scenario's structure (strict: unknown keys and wrong shapes are located) -----------
class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


Seconds = Annotated[float, Field(ge=0.0, le=MAX_TIME_S, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, le=MAX_TIME_S, allow_inf_nan=False)]


class _Step(_Strict):
    t: Seconds
    value: Any


class _Pulse(_Strict):
    period_s: Positive
    width_s: Positive
    start_s: Seconds = 0.0
    high: Any = None
    low: Any = None


class _Csv(_Strict):
    file: Annotated[str, Field(min_length=1)]
    time: str = "t"
    column: str | None = None
    interpolate: Literal["hold", "linear"] = "hold"


class _Random(_Strict):
    every_s: Annotated[float, Field(ge=MIN_EVERY_S, le=MAX_TIME_S, allow_inf_nan=False)]
    min: Any = None
    max: Any = None
    p: Annotated[float, Field(ge=0.0, le=1.0)] | None = None
    values: list[Any] | None = None


class _Timeline(_Strict):
    """One channel's timeline; a kind that is present must be of its shape (not null)."""

    steps: list[_Step] = Field(default=None)  # type: ignore[assignment]
    constant: Any = None
    pulse: _Pulse = Field(default=None)  # type: ignore[assignment]
    csv: _Csv = Field(default=None)  # type: ignore[assignment]
    random: _Random = Field(default=None)  # type: ignore[assignment]
    initial: Any = None


class _Scenario(_Strict):
    seed: int = Field(default=0, ge=0, lt=2**63)
    duration_s: Positive | None = None
    devices: dict[str, Any] = Field(default_factory=dict)


# -- timelines as they run -----------------------------------------------------------------
class Timeline(Protocol):
    """A channel's value as a function of the plant's time (ms, never decreasing)."""

    def at(self, now_ms: int) -> Any: ...


Recipe = Callable[[np.random.Generator], Timeline]
"""How a checked timeline is built, given its channel's random stream."""
Draw = Callable[[np.ndarray], list[Any]]
"""Values from uniform numbers in [0, 1), one each."""


@dataclass(frozen=True)
class Constant:
    """The same value all the time (also a channel without a timeline: its default)."""

    value: Any

    def at(self, now_ms: int) -> Any:
        return self.value


@dataclass(frozen=True)
class Steps:
    """The value of the last step at or before now; `initial` before the first."""

    times_ms: Sequence[float]
    values: Sequence[Any]
    initial: Any

    def at(self, now_ms: int) -> Any:
        i = bisect.bisect_right(self.times_ms, now_ms) - 1
        return self.initial if i < 0 else self.values[i]


@dataclass(frozen=True)
class Linear:
    """Straight lines between the rows (floats); `initial` before the first, then the last."""

    times_ms: Sequence[float]
    values: Sequence[float]
    initial: float

    def at(self, now_ms: int) -> float:
        i = bisect.bisect_right(self.times_ms, now_ms) - 1
        if i < 0:
            return self.initial
        if i + 1 >= len(self.times_ms):
            return self.values[-1]
        t0, t1 = self.times_ms[i], self.times_ms[i + 1]
        v0, v1 = self.values[i], self.values[i + 1]
        return v0 + (v1 - v0) * (now_ms - t0) / (t1 - t0)


@dataclass(frozen=True)
class Pulse:
    """`low` before `start_ms`, then `high` for `width_ms` at the start of every period."""

    start_ms: float
    period_ms: float
    width_ms: float
    high: Any
    low: Any

    def at(self, now_ms: int) -> Any:
        if now_ms < self.start_ms:
            return self.low
        return self.high if (now_ms - self.start_ms) % self.period_ms < self.width_ms else self.low


@dataclass
class Random:
    """A new value every `every_ms`, drawn from uniform numbers by `draw`.

    Draws are made RANDOM_CHUNK at a time in time order, so the value of each interval
    depends on the stream only, not on which instants were asked for.
    """

    every_ms: float
    draw: Draw
    rng: np.random.Generator
    chunk: list[Any] = field(default_factory=list)
    chunk_index: int = -1

    def at(self, now_ms: int) -> Any:
        k = int(now_ms // self.every_ms)
        while self.chunk_index < k // RANDOM_CHUNK:
            self.chunk = self.draw(self.rng.random(RANDOM_CHUNK))
            self.chunk_index += 1
        return self.chunk[k % RANDOM_CHUNK]


def default_value(vtype: ValueType) -> Any:
    """What a channel without a timeline gives: its type's zero (the registry's default)."""
    return type_default(vtype)


def _ms(seconds: float) -> float:
    """Seconds as milliseconds, rounded to the microsecond (2.2 s is exactly 2200 ms)."""
    return round(float(seconds) * 1000.0, 6)


def _fixed(timeline: Timeline) -> Recipe:
    return lambda rng: timeline


# -- reading and checking a scenario ----------------------------------------------------------
@dataclass
class Script:
    """A checked scenario: its seed, its duration and a recipe per scripted channel."""

    seed: int = 0
    duration_s: float | None = None
    recipes: dict[Channel, Recipe] = field(default_factory=dict)


def read_scenario(path: Path, devices: Mapping[str, SpecDevice]) -> tuple[Script, list[Diagnostic]]:
    """The scenario at `path` for these devices, and every problem found (never raises)."""
    try:
        doc = load_yaml(path, what="scenario")
    except SpecError as exc:
        return Script(), list(exc.diagnostics)
    reader = _Reader(doc, devices)
    script = reader.read()
    return script, _unique(reader.problems)


def _unique(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    return list(dict.fromkeys(diagnostics))


class _Reader:
    """Walks one scenario document, collecting located problems and building recipes."""

    def __init__(self, doc: LocatedDoc, devices: Mapping[str, SpecDevice]) -> None:
        self.doc = doc
        self.devices = devices
        self.problems: list[Diagnostic] = []
        self.csv_files: dict[Path, _CsvTable | None] = {}

    def error(
        self, path: Path_, message: str, *, key: bool = False, hint: str | None = None
    ) -> None:
        self.problems.append(self.doc.diag(path, message, key=key, hint=hint))

    def model(self, model: type[_Strict], data: Any, base: Path_) -> Any:
        """`data` validated by `model`, or None with its problems recorded."""
        try:
            return validate_model(model, self.doc, data, base)
        except SpecError as exc:
            self.problems += [_tidy(d) for d in exc.diagnostics]
            return None

    def read(self) -> Script:
        """The whole document: seed and duration, then each device's timelines."""
        if not isinstance(self.doc.data, dict):
            self.error((), "a scenario is a mapping of seed, duration_s and devices")
            return Script()
        top = self.model(_Scenario, self.doc.data, ())
        script = Script() if top is None else Script(top.seed, top.duration_s)
        devices = self.doc.data.get("devices")
        for name, data in devices.items() if isinstance(devices, dict) else ():
            self.device(name, data, script.recipes)
        return script

    def device(self, name: str, data: Any, recipes: dict[Channel, Recipe]) -> None:
        """One device's channels, each a recipe in `recipes` when it checks."""
        path = ("devices", name)
        device = self.devices.get(name)
        if device is None:
            scripted = [n for n, d in self.devices.items() if d.outputs]
            hint = did_you_mean(name, self.devices) or (
                f"the spec's devices with outputs: {', '.join(scripted) or 'none'}"
            )
            self.error(path, f"the spec has no device '{name}'", key=True, hint=hint)
            return
        if not isinstance(data, dict):
            self.error(path, f"device '{name}': expected a mapping of its output channels")
            return
        for channel, timeline in data.items():
            if self.known_channel(device, channel):
                recipe = self.channel(device, channel, timeline)
                if recipe is not None:
                    recipes[(name, channel)] = recipe

    def known_channel(self, device: SpecDevice, channel: str) -> bool:
        """Whether `channel` is an output of `device` (else the reason is reported)."""
        if channel in device.outputs:
            return True
        path = ("devices", device.name, channel)
        if channel in device.inputs:
            self.error(
                path,
                f"'{channel}' is an input of the real effector '{device.name}': effector "
                "inputs are recorded, not scripted",
                key=True,
                hint=_outputs_hint(device),
            )
            return False
        hint = did_you_mean(channel, device.outputs) or _outputs_hint(device)
        self.error(
            path, f"device '{device.name}' has no output channel '{channel}'", key=True, hint=hint
        )
        return False

    def channel(self, device: SpecDevice, channel: str, data: Any) -> Recipe | None:
        """One output channel's timeline, checked against the channel's type."""
        path: Path_ = ("devices", device.name, channel)
        vtype = device.outputs[channel]
        where = f"{device.name}.{channel}"
        if vtype.kind == "image":
            self.error(
                path,
                f"image channel {where} is not scripted: it gives a black image of its shape",
                key=True,
                hint="remove it from the scenario",
            )
            return None
        if not isinstance(data, dict):
            self.error(
                path,
                f"the timeline of {where}: expected a mapping with one of "
                + ", ".join(TIMELINE_KINDS),
                hint=f"e.g. {{constant: {json.dumps(data)}}}"
                if isinstance(data, (int, float, str))
                else None,
            )
            return None
        kind = self.timeline_kind(path, where, data)
        timeline = self.model(_Timeline, data, path)
        if kind is None or timeline is None:
            return None
        return _Channel(self, path, where, vtype, data).build(kind, timeline)

    def timeline_kind(self, path: Path_, where: str, data: dict[str, Any]) -> str | None:
        """The one timeline kind `data` gives, or None (reported, or an unknown key)."""
        kinds = [k for k in data if k in TIMELINE_KINDS]
        if not kinds:
            if all(k == "initial" for k in data):
                self.error(
                    path,
                    f"{where} has no timeline",
                    key=True,
                    hint="give one of " + ", ".join(TIMELINE_KINDS),
                )
            return None
        for extra in kinds[1:]:
            self.error(
                path + (extra,),
                f"{where} has two timelines, '{kinds[0]}' and '{extra}': give one",
                key=True,
            )
        if "initial" in data and kinds[0] not in ("steps", "csv"):
            self.error(
                path + ("initial",),
                f"'initial' is the value before the first step or row; a {kinds[0]} "
                "timeline has none",
                key=True,
            )
            return None
        return kinds[0] if len(kinds) == 1 else None

    def csv_table(self, path: Path_, file: str) -> _CsvTable | None:
        """The CSV file named at `path`, read once: relative to the scenario, in its folder or
        below it (a scenario cannot make redcube read, or quote, any other file)."""
        csv_path = Path(self.doc.file).parent / file
        try:
            base = Path(self.doc.file).parent.resolve()
            resolved = csv_path.resolve()
            inside = resolved.is_relative_to(base)
            found = inside and resolved.is_file()
        except (OSError, ValueError, RuntimeError) as exc:  # a NUL byte, a symlink loop
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            self.error(path, f"CSV path is not usable: {reason[:200]}")
            return None
        if resolved in self.csv_files:
            return self.csv_files[resolved]
        if not inside:
            self.error(
                path,
                "the CSV file must lie in the scenario's folder or below it",
                hint="copy it beside the scenario",
            )
            return None
        if not found:
            self.error(path, f"CSV file not found: {resolved}")
            return None
        table, problems = _CsvTable.read(csv_path)
        self.problems += problems
        self.csv_files[resolved] = table
        return table


def _tidy(diag: Diagnostic) -> Diagnostic:
    """A pydantic message without the name of a model class the user never wrote."""
    message = re.sub(r" or instance of _\w+", "", diag.message)
    return Diagnostic(diag.location, message, diag.severity, diag.hint)


def _outputs_hint(device: SpecDevice) -> str:
    if not device.outputs:
        return f"'{device.name}' has no output channels to script"
    return f"its output channels: {', '.join(device.outputs)}"


@dataclass
class _Channel:
    """One channel's timeline being checked: values read as its type, times in order."""

    reader: _Reader
    path: Path_
    where: str
    vtype: ValueType
    data: dict[str, Any]

    def error(self, sub: Path_, message: str, *, key: bool = False) -> None:
        self.reader.error(self.path + sub, message, key=key)

    def value(self, sub: Path_, data: Any) -> tuple[bool, Any]:
        """(True, the value) when `data` reads as the channel's type, else (False, None)."""
        try:
            return True, literal(self.vtype, data)
        except (ValueError, TypeError, OverflowError) as exc:
            self.error(sub, f"{exc} ({self.where} is {self.vtype})")
            return False, None

    def initial(self) -> tuple[bool, Any]:
        """The value before the first step or row: `initial`, or the type's default."""
        if "initial" not in self.data:
            return True, default_value(self.vtype)
        return self.value(("initial",), self.data["initial"])

    def build(self, kind: str, timeline: _Timeline) -> Recipe | None:
        """The recipe of the timeline's one kind, or None when its problems were reported."""
        build = {
            "steps": self.steps,
            "constant": self.constant,
            "pulse": self.pulse,
            "csv": self.csv,
            "random": self.random,
        }[kind]
        return build(getattr(timeline, kind))

    def constant(self, data: Any) -> Recipe | None:
        ok, value = self.value(("constant",), data)
        return _fixed(Constant(value)) if ok else None

    def steps(self, steps: list[_Step]) -> Recipe | None:
        if len(steps) > MAX_STEPS:
            self.error(("steps",), f"{len(steps)} steps; a timeline has at most {MAX_STEPS}")
            return None
        ok, initial = self.initial()
        values = [self.value(("steps", i, "value"), s.value) for i, s in enumerate(steps)]
        ok = self.increasing([s.t for s in steps]) and ok
        if not ok or not all(good for good, _ in values):
            return None
        times = [_ms(s.t) for s in steps]
        return _fixed(Steps(times, [v for _, v in values], initial))

    def increasing(self, times: Sequence[float]) -> bool:
        """Whether the step times increase strictly (the first that does not is reported)."""
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                self.error(
                    ("steps", i, "t"),
                    f"step times must increase strictly: {times[i]} after {times[i - 1]}",
                )
                return False
        return True

    def pulse(self, pulse: _Pulse) -> Recipe | None:
        ok = True
        if pulse.width_s >= pulse.period_s:
            self.error(
                ("pulse", "width_s"),
                f"width_s {pulse.width_s} must be less than period_s {pulse.period_s}",
            )
            ok = False
        high = self.level("high", pulse.high, _pulse_high(self.vtype))
        low = self.level("low", pulse.low, default_value(self.vtype))
        if not ok or high is None or low is None:
            return None
        return _fixed(
            Pulse(_ms(pulse.start_s), _ms(pulse.period_s), _ms(pulse.width_s), high[0], low[0])
        )

    def level(self, key: str, data: Any, default: Any) -> tuple[Any] | None:
        """A pulse's high or low value, in a 1-tuple (None when it is wrong or missing)."""
        if key not in self.data["pulse"]:
            if default is None:
                self.error(("pulse",), f"a pulse of {self.where} ({self.vtype}) needs '{key}'")
                return None
            return (default,)
        ok, value = self.value(("pulse", key), data)
        return (value,) if ok else None

    def csv(self, spec: _Csv) -> Recipe | None:
        if self.vtype.kind not in CSV_KINDS:
            self.error(("csv",), f"a CSV timeline gives {', '.join(CSV_KINDS)}, not {self.vtype}")
            return None
        if spec.interpolate == "linear" and self.vtype.kind != "float":
            self.error(
                ("csv", "interpolate"),
                f"linear interpolation is for float channels; {self.where} is {self.vtype}",
            )
            return None
        ok, initial = self.initial()
        table = self.reader.csv_table(self.path + ("csv", "file"), spec.file)
        if table is None or not ok:
            return None
        column = spec.column or self.path[-1]
        series = table.series(self, spec.time, str(column))
        if series is None:
            return None
        times, values = series
        if spec.interpolate == "linear":
            return _fixed(Linear(times, values, initial))
        return _fixed(Steps(times, values, initial))

    def random(self, spec: _Random) -> Recipe | None:
        kind = self.vtype.kind
        if kind not in RANDOM_KEYS:
            self.error(
                ("random",),
                f"a random timeline gives {', '.join(RANDOM_KEYS)}, not {self.vtype}",
            )
            return None
        given = self.data["random"]
        ok = True
        for key in ("min", "max", "p", "values"):
            if key in given and key not in RANDOM_KEYS[kind]:
                wanted = " and ".join(RANDOM_KEYS[kind])
                self.error(("random", key), f"random {kind} takes {wanted}, not '{key}'", key=True)
                ok = False
        draw = self.draw(kind, spec, given) if ok else None
        if draw is None:
            return None
        every = _ms(spec.every_s)
        return lambda rng: Random(every, draw, rng)

    def draw(self, kind: str, spec: _Random, given: dict[str, Any]) -> Draw | None:
        """How uniform numbers become the channel's values (uniform, Bernoulli, a choice)."""
        if kind in ("float", "int"):
            return self.uniform(spec, given)
        if kind == "bool":
            if spec.p is None:
                self.error(("random",), f"random bool ({self.where}) needs p, the chance of true")
                return None
            p = spec.p
            return lambda u: [bool(x < p) for x in u]
        choices = self.choices(spec)
        if not choices:
            return None
        return lambda u: [choices[min(int(x * len(choices)), len(choices) - 1)] for x in u]

    def uniform(self, spec: _Random, given: dict[str, Any]) -> Draw | None:
        missing = [k for k in ("min", "max") if k not in given]
        if missing:
            self.error(("random",), f"random {self.vtype.kind} ({self.where}) needs min and max")
            return None
        lo, hi = self.value(("random", "min"), spec.min), self.value(("random", "max"), spec.max)
        if not (lo[0] and hi[0]):
            return None
        low, high = lo[1], hi[1]
        if low > high:
            self.error(("random", "min"), f"min {low} is greater than max {high}")
            return None
        if not math.isfinite(high - low):
            self.error(("random", "min"), f"min {low} and max {high} are too far apart")
            return None
        if self.vtype.kind == "int":
            span = high - low + 1
            return lambda u: [min(low + int(x * span), high) for x in u]
        return lambda u: [float(low + (high - low) * x) for x in u]

    def choices(self, spec: _Random) -> list[str]:
        """The enum values a random timeline picks among (default: all the declared ones)."""
        if spec.values is None:
            return list(self.vtype.values)
        if not spec.values:
            self.error(("random", "values"), "values: give at least one")
            return []
        read = [self.value(("random", "values", i), v) for i, v in enumerate(spec.values)]
        return [v for _, v in read] if all(ok for ok, _ in read) else []


def _pulse_high(vtype: ValueType) -> Any:
    """A pulse's default high level: true, or 1 (None: the type has no obvious one)."""
    return {"bool": True, "float": 1.0, "int": 1}.get(vtype.kind)


# -- CSV files ----------------------------------------------------------------------------
Cell = tuple[int, str]
"""A CSV cell: its 1-based column in the line and its text, stripped."""


@dataclass
class _CsvTable:
    """A CSV file's header and rows, with the place of every cell for the messages."""

    file: str
    header: list[Cell]
    rows: list[tuple[int, list[Cell]]]

    @classmethod
    def read(cls, path: Path) -> tuple[_CsvTable | None, list[Diagnostic]]:
        """The table at `path`, or None and the located reason it cannot be read."""
        name = str(path)
        text, problem = _csv_text(path)
        if text is None:
            return None, [Diagnostic(Location(name, 1, 1), problem)]
        # Lines as YAML and the excerpts count them, so a place is where the caret shows it.
        lines = list(enumerate(LINE_BREAK.split(text), start=1))
        lines = [(n, line) for n, line in lines if line.strip()]
        if not lines:
            return None, [Diagnostic(Location(name, 1, 1), "CSV file is empty: no header")]
        if len(lines) - 1 > MAX_CSV_ROWS:
            where = Location(name, lines[MAX_CSV_ROWS + 1][0], 1)
            return None, [Diagnostic(where, f"CSV file has more than {MAX_CSV_ROWS} rows")]
        rows, problems = [], []
        for number, line in lines:
            cells = _cells(line)
            if cells is None:
                problems.append(
                    Diagnostic(Location(name, number, len(line) + 1), "unterminated quote")
                )
            else:
                rows.append((number, cells))
        if problems:
            return None, problems[:MAX_CSV_ERRORS]
        return cls.checked(name, rows)

    @classmethod
    def checked(
        cls, name: str, rows: list[tuple[int, list[Cell]]]
    ) -> tuple[_CsvTable | None, list[Diagnostic]]:
        number, header = rows[0]
        seen: set[str] = set()
        for col, text in header:
            if text in seen or not text:
                what = "an empty" if not text else f"a second '{text}'"
                return None, [Diagnostic(Location(name, number, col), f"header has {what} column")]
            seen.add(text)
        if len(rows) == 1:
            return None, [Diagnostic(Location(name, number, 1), "CSV file has no rows")]
        return cls(name, header, rows[1:]), []

    def column(self, channel: _Channel, name: str, key: str) -> int | None:
        names = [text for _, text in self.header]
        if name in names:
            return names.index(name)
        hint = did_you_mean(name, names) or f"its columns: {', '.join(names)}"
        channel.reader.error(
            channel.path + ("csv", key), f"CSV file {self.file} has no column '{name}'", hint=hint
        )
        return None

    def series(
        self, channel: _Channel, time: str, column: str
    ) -> tuple[list[float], list[Any]] | None:
        """The (times in ms, values) of one column, or None with the bad cells reported."""
        key = "column" if "column" in channel.data["csv"] else "file"
        t_col, v_col = self.column(channel, time, "time"), self.column(channel, column, key)
        if t_col is None or v_col is None:
            return None
        times, values, problems = [], [], []
        previous = -math.inf
        for number, cells in self.rows:
            if len(cells) <= max(t_col, v_col):
                at = Location(self.file, number, cells[-1][0])
                n, wanted = len(cells), len(self.header)
                message = f"row has {n} cell{'' if n == 1 else 's'}; the header has {wanted}"
                problems.append(Diagnostic(at, message))
            else:
                t, problem = _csv_time(cells[t_col][1], previous)
                value, bad = _csv_value(channel.vtype, cells[v_col][1])
                if bad:
                    bad = f"column '{column}': {bad} ({channel.where} is {channel.vtype})"
                for cell, message in ((cells[t_col], problem), (cells[v_col], bad)):
                    if message:
                        problems.append(Diagnostic(Location(self.file, number, cell[0]), message))
                previous = t if t is not None else previous
                times.append(_ms(t or 0.0))
                values.append(value)
            if len(problems) >= MAX_CSV_ERRORS:
                break
        channel.reader.problems += problems
        return None if problems else (times, values)


def _csv_text(path: Path) -> tuple[str | None, str]:
    """The file's text, or None and why it cannot be had."""
    try:
        size = path.stat().st_size
        if size > MAX_CSV_BYTES:
            return None, f"CSV file is {size} bytes; the limit is {MAX_CSV_BYTES}"
        return path.read_bytes().decode("utf-8-sig"), ""
    except OSError as exc:
        return None, f"cannot read the CSV file: {exc.strerror}"
    except UnicodeDecodeError:
        return None, "CSV file is not UTF-8 text"


def _cells(line: str) -> list[Cell] | None:
    """The comma-separated cells of one line (RFC 4180 quotes within the line), or None for
    an unterminated quote."""
    if '"' not in line:
        cells, col = [], 1
        for text in line.split(","):
            cells.append((col + len(text) - len(text.lstrip()), text.strip()))
            col += len(text) + 1
        return cells
    cells, buf, start, quoted, i = [], [], 0, False, 0
    while i < len(line):
        c = line[i]
        if quoted and c == '"' and line[i + 1 : i + 2] == '"':
            buf.append('"')
            i += 1
        elif c == '"':
            quoted = not quoted
        elif c == "," and not quoted:
            cells.append(_cell(line, start, i, buf))
            buf, start = [], i + 1
        else:
            buf.append(c)
        i += 1
    if quoted:
        return None
    cells.append(_cell(line, start, len(line), buf))
    return cells


def _cell(line: str, start: int, end: int, buf: list[str]) -> Cell:
    raw = line[start:end]
    return start + 1 + len(raw) - len(raw.lstrip()), "".join(buf).strip()


def _csv_time(text: str, previous: float) -> tuple[float | None, str | None]:
    """A time cell in seconds, or None and what is wrong with it."""
    try:
        t = float(text)
    except ValueError:
        return None, f"time '{text}' is not a number"
    if not math.isfinite(t) or not 0.0 <= t <= MAX_TIME_S:
        return None, f"time {text} is outside 0–{MAX_TIME_S:g} s"
    if t <= previous:
        return None, f"times must increase strictly: {t} after {previous}"
    return t, None


_BOOLS = {"true": True, "1": True, "false": False, "0": False}


def _csv_value(vtype: ValueType, text: str) -> tuple[Any, str | None]:
    """A value cell read as the channel's type, or None and what is wrong with it."""
    kind = vtype.kind
    try:
        if kind == "float":
            value = float(text)
            if math.isfinite(value):
                return value, None
        elif kind == "int":
            return int(text), None
        elif kind == "bool" and text.lower() in _BOOLS:
            return _BOOLS[text.lower()], None
        elif kind == "enum" and text in vtype.values:
            return text, None
    except ValueError:
        pass
    wanted = {
        "float": "a finite number",
        "int": "an integer",
        "bool": "true, false, 1 or 0",
        "enum": "one of " + ", ".join(vtype.values),
    }[kind]
    return None, f"'{text}' is not {wanted}"


# -- the plant ------------------------------------------------------------------------------
@dataclass(frozen=True)
class _ScriptedSnapshot:
    """The scripted plant's state between two ticks: its clock, what it recorded, and each
    random timeline's generator state and drawn values."""

    now_ms: int
    recorded: dict[str, dict[str, list[list[Any]]]]
    commands: dict[str, int]
    randoms: dict[tuple[str, str], tuple[dict[str, Any], list[Any], int]]


class ScriptedPlant(Plant):
    """Receptor outputs from the scenario's timelines; effector commands recorded."""

    accepts_scenario = True
    supports_gui = False
    supports_video = False
    supports_snapshot = True

    @classmethod
    def declare_devices(
        cls, params: Mapping[str, Any], spec_devices: Mapping[str, SpecDevice]
    ) -> Mapping[str, DeviceDecl]:
        """Exactly the spec's devices: a scripted world fits any."""
        return {
            name: DeviceDecl(d.kind, dict(d.inputs), dict(d.outputs), None, None)
            for name, d in spec_devices.items()
        }

    @classmethod
    def check(cls, request: PlantRequest) -> list[Problem | Diagnostic]:
        """Images without a shape, any plant parameter, and the scenario's problems."""
        problems: list[Problem | Diagnostic] = []
        for name, device in request.devices.items():
            for ch, vtype in device.outputs.items():
                if vtype.kind == "image" and not vtype.shape:
                    problems.append(_shapeless(name, ch))
        for key in request.params:
            problems.append(
                Problem(
                    ("plant", "params", key),
                    f"the scripted plant reads no parameter '{key}'",
                    hint="its timelines are in the scenario file (plant.scenario)",
                )
            )
        if request.scenario is not None:
            problems += read_scenario(Path(request.scenario), request.devices)[1]
        return problems

    # -- a run -------------------------------------------------------------------------
    def __init__(self, request: PlantRequest) -> None:
        super().__init__(request)
        script = Script()
        if request.scenario is not None:
            script, problems = read_scenario(Path(request.scenario), request.devices)
            if problems:
                raise SpecError(problems)
        self._script = script
        self._seed = script.seed if request.seed is None else int(request.seed)
        self._timelines = self._build(script)
        self.now_ms = 0
        self._recorded: dict[str, dict[str, list[list[Any]]]] = {
            name: {ch: [] for ch in d.inputs}
            for name, d in request.devices.items()
            if d.kind == REAL_EFFECTOR
        }
        self._commands = dict.fromkeys(self._recorded, 0)

    def _build(self, script: Script) -> dict[str, dict[str, Timeline]]:
        """Every output channel's timeline, random ones on their own spawned streams."""
        devices = self.request.devices
        order = sorted((name, ch) for name, d in devices.items() for ch in d.outputs)
        streams = dict(zip(order, np.random.default_rng(self._seed).spawn(len(order)), strict=True))
        timelines: dict[str, dict[str, Timeline]] = {}
        for name, device in devices.items():
            for ch, vtype in device.outputs.items():
                recipe = script.recipes.get((name, ch))
                if recipe is None and vtype.kind == "image" and not vtype.shape:
                    raise ValueError(_shapeless(name, ch).message)
                timeline = recipe(streams[(name, ch)]) if recipe else Constant(default_value(vtype))
                timelines.setdefault(name, {})[ch] = timeline
        return timelines

    @property
    def seed(self) -> int:
        return self._seed

    def sense(self, device: str) -> Mapping[str, Any] | None:
        """Every output channel of `device` now (fresh copies); None when it has none."""
        timelines = self._timelines.get(device)
        if not timelines:
            return None
        return {ch: copy_value(t.at(self.now_ms)) for ch, t in timelines.items()}

    def actuate(self, device: str, values: Mapping[str, Any]) -> None:
        """Record a command: a channel's timeline grows only when its value changes."""
        channels = self._recorded.setdefault(device, {})
        self._commands[device] = self._commands.get(device, 0) + 1
        t_s = self.now_ms / 1000.0
        for ch, value in values.items():
            timeline = channels.setdefault(ch, [])
            data = to_json(value)
            if not timeline or timeline[-1][1] != data:
                timeline.append([t_s, data])

    def advance(self, ms: int) -> None:
        self.now_ms += int(ms)

    def duration_ms(self) -> int | None:
        duration = self._script.duration_s
        return None if duration is None else round(duration * 1000.0)

    def summary(self) -> dict[str, Any]:
        """The seed, each effector channel's changes `[[t_s, value], ...]`, command counts."""
        return {
            "seed": self._seed,
            "effectors": {
                d: {ch: [list(p) for p in tl] for ch, tl in chs.items()}
                for d, chs in self._recorded.items()
            },
            "commands": dict(self._commands),
        }

    def snapshot(self) -> _ScriptedSnapshot:
        """The clock, the recorded commands, and each random timeline's generator state
        and drawn values (the other timelines are functions of the time alone)."""
        return _ScriptedSnapshot(
            now_ms=self.now_ms,
            recorded=copy.deepcopy(self._recorded),
            commands=dict(self._commands),
            randoms={
                (name, ch): (
                    copy.deepcopy(t.rng.bit_generator.state),
                    [copy_value(v) for v in t.chunk],
                    t.chunk_index,
                )
                for name, chs in self._timelines.items()
                for ch, t in chs.items()
                if isinstance(t, Random)
            },
        )

    def restore(self, snapshot: Any) -> None:
        if not isinstance(snapshot, _ScriptedSnapshot):
            raise SnapshotError(
                f"the scripted plant cannot restore {type(snapshot).__name__}: not its snapshot"
            )
        self.now_ms = snapshot.now_ms
        self._recorded = copy.deepcopy(snapshot.recorded)
        self._commands = dict(snapshot.commands)
        for (name, ch), (state, chunk, index) in snapshot.randoms.items():
            timeline = self._timelines[name][ch]
            assert isinstance(timeline, Random)
            timeline.rng.bit_generator.state = copy.deepcopy(state)
            timeline.chunk = [copy_value(v) for v in chunk]
            timeline.chunk_index = index

    def progress_text(self) -> str:
        n = sum(self._commands.values())
        return f"{n} command{'' if n == 1 else 's'} recorded"


def _shapeless(device: str, channel: str) -> Problem:
    return Problem(
        ("devices", device, "outputs", channel),
        f"image channel {device}.{channel} has no shape: the scripted plant gives a black "
        "image of the declared shape",
        hint="declare it, e.g. shape: [480, 640, 3]",
    )
