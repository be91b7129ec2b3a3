"""The plant contract: what a simulated (or scripted) world gives the interpreter.

A plant is the world a spec's real effectors and real receptors live in. It declares its
devices — kind, channels with their types, and the periods it can serve — so that
`redcube validate` can check a spec against it without starting anything, and it is then
driven by the interpreter through a handful of methods, every one but `sense` and
`advance` with a default here (the shape of httpx's `BaseTransport`: subclass, write the
methods your world needs, inherit the rest).

The interpreter's use of a plant, per tick of the base step (see docs/semantics.md):
`sense(device)` once for each device whose period divides the tick, then the
subsystems' steps, then `actuate(device, values)` for each command written in the tick,
then `advance(base_step_ms)`. `finished` is asked before every tick. Two optional hooks
let viewers see the run: `observe(view)` hands the plant the run's view once (a video can
show each subsystem's behaviour), `bodies()` gives ground-truth poses for a recording.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from redcube.errors import Diagnostic, SnapshotError
from redcube.spec.types import ValueType

if TYPE_CHECKING:
    from redcube.runtime.observe import RunView

REAL_EFFECTOR = "real_effector"
REAL_RECEPTOR = "real_receptor"


def channel(
    kind: str,
    unit: str | None = None,
    *,
    size: int | None = None,
    values: Iterable[str] = (),
    shape: tuple[int, ...] | None = None,
) -> ValueType:
    """A channel's type, in the spec's vocabulary: `channel("float", "degC")`,
    `channel("vector", "rad", size=6)`, `channel("enum", values=["OFF", "ON"])`,
    `channel("image", shape=(480, 640, 3))`."""
    return ValueType(kind, unit=unit, size=size, values=tuple(values), shape=shape)


@dataclass(frozen=True)
class DeviceDecl:
    """One device a plant offers: a real effector (takes `inputs`) or a real receptor
    (gives `outputs`).

    `periods` are the device periods (ms) the plant can serve; None means any whole number
    of milliseconds. `params` names the device parameters the plant reads, each with a line
    saying what it is; a spec's device parameter not named is refused (`{}`: the plant reads
    none). None: the plant does not check them.
    """

    kind: str
    inputs: Mapping[str, ValueType] = field(default_factory=dict)
    outputs: Mapping[str, ValueType] = field(default_factory=dict)
    periods: tuple[int, ...] | None = None
    params: Mapping[str, str] | None = None
    meaning: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in (REAL_EFFECTOR, REAL_RECEPTOR):
            raise ValueError(f"a device is a {REAL_EFFECTOR} or a {REAL_RECEPTOR}, not {self.kind}")


def effector(
    inputs: Mapping[str, ValueType],
    outputs: Mapping[str, ValueType] | None = None,
    *,
    periods: tuple[int, ...] | None = None,
    params: Mapping[str, str] | None = None,
    meaning: str | None = None,
) -> DeviceDecl:
    """A real effector: the channels it takes (and, optionally, what it reports back)."""
    return DeviceDecl(REAL_EFFECTOR, dict(inputs), dict(outputs or {}), periods, params, meaning)


def receptor(
    outputs: Mapping[str, ValueType],
    *,
    periods: tuple[int, ...] | None = None,
    params: Mapping[str, str] | None = None,
    meaning: str | None = None,
) -> DeviceDecl:
    """A real receptor: the channels it gives."""
    return DeviceDecl(REAL_RECEPTOR, {}, dict(outputs), periods, params, meaning)


@dataclass(frozen=True)
class SpecDevice:
    """A device as the spec declares it, handed to a plant (kind, period, channels, params)."""

    name: str
    kind: str
    period_ms: int
    inputs: Mapping[str, ValueType]
    outputs: Mapping[str, ValueType]
    params: Mapping[str, Any]


@dataclass(frozen=True)
class PlantRequest:
    """Everything a plant is started with; also what `check` is given (seed None, no gui).

    `scenario` is the scenario file (the spec's, or `--scenario`), `params` the spec's
    `plant.params`, `devices` the spec's devices by name. A plant takes all its randomness
    from one generator seeded with `seed` (None: the plant's own default, e.g. the
    scenario's seed), and reports the seed it used as `Plant.seed`.
    """

    params: Mapping[str, Any] = field(default_factory=dict)
    devices: Mapping[str, SpecDevice] = field(default_factory=dict)
    scenario: Path | None = None
    seed: int | None = None
    gui: bool = False
    video: Path | None = None
    base_step_ms: int = 1
    spec_file: str = "<spec>"


@dataclass(frozen=True)
class Problem:
    """Something wrong with the spec's use of a plant, at a place in the spec.

    `path` is a key path in the spec file, e.g. `("plant", "params", "gain")` or
    `("devices", "R1", "params", "fov_deg")`; validate prints it as `file:line:col`.
    """

    path: tuple[str | int, ...]
    message: str
    hint: str | None = None
    key: bool = False  # point at the key (a name that should not be there), not its value


@dataclass(frozen=True)
class Body:
    """A body of the world as a viewer draws it: its pose in frame 0 (`xyz` in m, `quat`
    as x, y, z, w) and, optionally, a box of `size` (m, full edges) of colour `rgb`
    (0..1). A camera gives its 3x3 pinhole matrix `intrinsics` and `image_size` (width,
    height) and names its `device`; its frame is the optical one (x right, y down, z
    forward). `static`: it never moves (drawn once)."""

    xyz: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    size: tuple[float, float, float] | None = None
    rgb: tuple[float, float, float] | None = None
    label: str | None = None
    intrinsics: tuple[tuple[float, float, float], ...] | None = None
    image_size: tuple[int, int] | None = None
    device: str | None = None
    static: bool = False


class Plant:
    """Base class of every plant. Subclass it, declare `devices`, write `sense` and
    `advance`; everything else has a default.

    Class attributes:
    - `devices`: the devices the plant offers, by name (override `declare_devices` when
      they depend on the plant's parameters);
    - `supports_gui`: the plant can open a window (`redcube run --gui`);
    - `supports_video`: the plant can write a video (`redcube run --video`);
    - `accepts_scenario`: the plant reads a scenario file;
    - `default_duration_s`: how long a run lasts when neither `--duration` nor the plant's
      `duration_ms()` says;
    - `supports_snapshot`: the plant writes `snapshot` and `restore`.
    """

    devices: ClassVar[Mapping[str, DeviceDecl]] = {}
    supports_gui: ClassVar[bool] = False
    supports_video: ClassVar[bool] = False
    accepts_scenario: ClassVar[bool] = False
    default_duration_s: ClassVar[float] = 10.0
    supports_snapshot: ClassVar[bool] = False

    # -- declared before anything runs (validate calls these) ----------------------------
    @classmethod
    def declare_devices(
        cls, params: Mapping[str, Any], spec_devices: Mapping[str, SpecDevice]
    ) -> Mapping[str, DeviceDecl]:
        """The devices offered with these plant parameters (default: `cls.devices`)."""
        return cls.devices

    @classmethod
    def check(cls, request: PlantRequest) -> Iterable[Problem | Diagnostic]:
        """Problems with the parameters and the scenario, found without starting the world.

        Called by `redcube validate` (with the spec's scenario) and by `redcube run` (with
        the scenario it will run). Scenario problems are Diagnostics located in the
        scenario file; parameter problems are Problems located in the spec.
        """
        return ()

    # -- a run -------------------------------------------------------------------------
    def __init__(self, request: PlantRequest) -> None:
        self.request = request

    @property
    def seed(self) -> int:
        """The seed the plant's randomness came from (for the report)."""
        return 0 if self.request.seed is None else int(self.request.seed)

    def sense(self, device: str) -> Mapping[str, Any] | None:
        """The outputs of a real receptor (or an effector's report) now; None when the
        device has nothing new this time (e.g. a lost camera frame)."""
        raise NotImplementedError(f"{type(self).__name__} does not implement sense()")

    def actuate(self, device: str, values: Mapping[str, Any]) -> None:
        """A command written to a real effector in this tick; it acts from the next
        `advance`. Default: ignored."""

    def advance(self, ms: int) -> None:
        """Move the world on by `ms` milliseconds (the spec's base step)."""
        raise NotImplementedError(f"{type(self).__name__} does not implement advance()")

    @property
    def finished(self) -> bool:
        """Whether the world has nothing more to do; the run then stops. Default: never."""
        return False

    def duration_ms(self) -> int | None:
        """How long a run lasts when `--duration` is not given (None: `default_duration_s`)."""
        return None

    def summary(self) -> dict[str, Any]:
        """What happened, for the report's `plant` section (JSON-ready values)."""
        return {}

    def progress_text(self) -> str:
        """A few words for the progress bar, e.g. 'red cubes binned 2/3'."""
        return ""

    # -- snapshot and restore (optional) -------------------------------------------------
    def snapshot(self) -> Any:
        """The world's whole state now, between two ticks — bodies, clocks, what was
        recorded, and the state of every random generator — as a value `restore` takes.
        It must not change as the run goes on (copy what the world keeps changing).
        Default: SnapshotError (the plant cannot snapshot its world)."""
        raise SnapshotError(
            f"plant {type(self).__name__} cannot snapshot its world (it has no snapshot())"
        )

    def restore(self, snapshot: Any) -> None:
        """Put the world back in the state `snapshot()` gave; the same snapshot may be
        restored several times, so leave it unchanged. Default: SnapshotError."""
        raise SnapshotError(
            f"plant {type(self).__name__} cannot restore a snapshot (it has no restore())"
        )

    # -- watching a run (optional) ------------------------------------------------------
    def observe(self, view: RunView) -> None:
        """Called once before the first tick with the run's view (redcube.runtime.observe):
        each subsystem's behaviour, memory and last writes, kept up to date after every
        tick's commit. A plant that draws what the agent does (a video with the behaviours
        on it) keeps it and reads it when it draws; the view is never the agent's channel.
        Default: ignored."""

    def bodies(self) -> Mapping[str, Body]:
        """The world's bodies now, by stable names, for viewers (`redcube run --rerun`):
        ground truth, never an agent channel. Asked every few tens of simulated
        milliseconds while a recording is written. Default: none."""
        return {}

    def close(self) -> None:
        """Release the world's resources; called once, however the run ended."""

    def __enter__(self) -> Plant:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def spec_devices(devices: Mapping[str, Any]) -> dict[str, SpecDevice]:
    """The spec's devices (`ir.Device`) in the form plants are given."""
    return {
        name: SpecDevice(
            name,
            d.kind,
            d.period_ms,
            {f: fd.vtype for f, fd in d.inputs.items()},
            {f: fd.vtype for f, fd in d.outputs.items()},
            dict(d.params),
        )
        for name, d in devices.items()
    }
