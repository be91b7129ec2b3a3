"""A room heated by an electric heater: the plant of `thermostat.yaml`, written by its user.

The room is one lump of air (and whatever warms with it) at temperature T, losing heat to
the outside through its walls and gaining the heater's power P:

    dT/dt = (T_out - T) / tau + P / C

with tau the room's thermal time constant (s) and C its heat capacity (J/K). The heater's
power is held between commands, so over one step of dt seconds the model is solved
exactly, whatever dt is:

    T(t + dt) = T_ss + (T(t) - T_ss) * exp(-dt / tau),   T_ss = T_out + tau * P / C

Devices: the thermometer `T1` (a real receptor: `temp` in degC, with Gaussian noise) and
the heater `H1` (a real effector: `power` in W, held until the next command and clamped to
0 .. the heater's rated power). Parameters come from the spec's `plant.params`; `check`
refuses bad ones before anything runs, each at its place in the spec.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from redcube.plants import Plant, PlantRequest, Problem, channel, effector, receptor
from redcube.spec.source import did_you_mean

DEFAULT_SEED = 1
"""The seed of the thermometer's noise when `redcube run` is given no --seed."""
TIMELINE_EVERY_MS = 10_000
"""The report's temperature timeline holds one sample every 10 simulated seconds."""


@dataclass(frozen=True)
class Number:
    """One numeric parameter: its default, what it is, and the range it must lie in."""

    default: float
    meaning: str
    low: float
    high: float
    low_open: bool = False  # the low end itself is refused (tau and C must be > 0)

    def fault(self, value: float) -> str | None:
        """What is wrong with `value` (a finite number), or None."""
        too_low = value <= self.low if self.low_open else value < self.low
        if too_low or value > self.high:
            left = "(" if self.low_open else "["
            return f"is {value:g}, outside {left}{self.low:g}, {self.high:g}]"
        return None


NUMBERS: dict[str, Number] = {
    "initial_degc": Number(15.0, "the room's temperature at t = 0 (degC)", -50.0, 60.0),
    "outside_degc": Number(5.0, "the outside temperature (degC)", -50.0, 60.0),
    "tau_s": Number(900.0, "the room's thermal time constant (s)", 0.0, 1e7, low_open=True),
    "capacity_j_per_k": Number(
        72_000.0, "the heat capacity of the room (J/K)", 0.0, 1e10, low_open=True
    ),
    "heater_max_w": Number(2000.0, "the heater's rated power (W)", 0.0, 1e6),
    "noise_degc": Number(0.05, "the thermometer's noise, one standard deviation (degC)", 0.0, 10),
    "duration_s": Number(
        2400.0, "how long a run lasts without --duration (s)", 0.0, 1e7, low_open=True
    ),
}
BAND = "band_degc"
DEFAULT_BAND = (20.5, 21.5)
PARAMS = {**{k: n.meaning for k, n in NUMBERS.items()}, BAND: "the comfort band scored [degC]"}
"""Every key `plant.params` may hold, with what it means."""


@dataclass(frozen=True)
class RoomParams:
    """The room's parameters, defaults filled in (read only after `check` found no fault)."""

    initial_degc: float
    outside_degc: float
    tau_s: float
    capacity_j_per_k: float
    heater_max_w: float
    noise_degc: float
    duration_s: float
    band_degc: tuple[float, float]

    @classmethod
    def read(cls, params: Mapping[str, Any]) -> RoomParams:
        numbers = {k: float(params.get(k, n.default)) for k, n in NUMBERS.items()}
        low, high = params.get(BAND, DEFAULT_BAND)
        return cls(**numbers, band_degc=(float(low), float(high)))

    def steady_degc(self, power_w: float) -> float:
        """Where the room's temperature settles with the heater at `power_w`."""
        return self.outside_degc + self.tau_s * power_w / self.capacity_j_per_k


def param_problems(params: Mapping[str, Any]) -> list[Problem]:
    """Every fault of `plant.params`: unknown keys, non-numbers, non-finite or out of range."""
    problems: list[Problem] = []
    for key, value in params.items():
        at = ("plant", "params", key)
        if key == BAND:
            problems += _band_problems(value)
        elif key not in NUMBERS:
            hint = did_you_mean(key, PARAMS) or "the room reads: " + ", ".join(PARAMS)
            problems.append(Problem(at, f"the room has no parameter '{key}'", hint, key=True))
        else:
            fault = _number_fault(value) or NUMBERS[key].fault(float(value))
            if fault is not None:
                problems.append(Problem(at, f"{key} {fault}", f"{key}: {NUMBERS[key].meaning}"))
    return problems


def _number_fault(value: Any) -> str | None:
    """Why `value` is not a finite number, or None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"must be a number, not {type(value).__name__}"
    if not math.isfinite(value):
        return f"must be finite, not {value}"
    return None


def _band_problems(value: Any) -> list[Problem]:
    at = ("plant", "params", BAND)
    hint = f"{BAND}: [low, high], e.g. [{DEFAULT_BAND[0]}, {DEFAULT_BAND[1]}]"
    if not isinstance(value, list) or len(value) != 2:
        return [Problem(at, f"{BAND} must be a list of two temperatures", hint)]
    for i, end in enumerate(value):
        fault = _number_fault(end)
        if fault is not None:
            return [Problem(at + (i,), f"{BAND}[{i}] {fault}", hint)]
    if not value[0] < value[1]:
        return [Problem(at, f"{BAND} must rise: {value[0]} is not below {value[1]}", hint)]
    return []


class Room(Plant):
    """A room, its heater `H1` and its thermometer `T1`, as a first-order thermal model."""

    devices = {
        "T1": receptor(
            {"temp": channel("float", "degC")},
            periods=(1000, 2000, 5000, 10_000),
            params={},
            meaning="the thermometer: one conversion takes 750 ms, so at most one a second",
        ),
        "H1": effector(
            {"power": channel("float", "W")},
            params={},
            meaning="the electric heater; it holds the last power commanded",
        ),
    }
    default_duration_s = NUMBERS["duration_s"].default

    @classmethod
    def check(cls, request: PlantRequest) -> Iterable[Problem]:
        return param_problems(request.params)

    def __init__(self, request: PlantRequest) -> None:
        super().__init__(request)
        problems = param_problems(request.params)
        if problems:  # `check` refused them already; kept for direct use
            raise ValueError("; ".join(p.message for p in problems))
        self.params = RoomParams.read(request.params)
        self._seed = DEFAULT_SEED if request.seed is None else int(request.seed)
        self.rng = np.random.default_rng(self._seed)
        self.t_ms = 0
        self.temp = self.params.initial_degc
        self.power = 0.0
        self.record = Record(self.params.band_degc)
        self.record.sample(0, self.temp, self.power)

    @property
    def seed(self) -> int:
        return self._seed

    def sense(self, device: str) -> Mapping[str, Any] | None:
        """The thermometer's reading: the room's temperature plus its noise."""
        if device != "T1":
            return None
        noise = float(self.rng.normal(0.0, self.params.noise_degc))
        return {"temp": self.temp + noise}

    def actuate(self, device: str, values: Mapping[str, Any]) -> None:
        """A new power for the heater, clamped to what it can give; NaN is a fault."""
        if device != "H1":
            return
        power = float(values["power"])
        if not math.isfinite(power):
            raise ValueError(f"the heater cannot give {power} W")
        self.power = min(max(power, 0.0), self.params.heater_max_w)

    def advance(self, ms: int) -> None:
        """The exact solution of the model over `ms`, the heater's power held."""
        steady = self.params.steady_degc(self.power)
        decay = math.exp(-ms / 1000.0 / self.params.tau_s)
        self.temp = steady + (self.temp - steady) * decay
        self.t_ms += ms
        self.record.step(self.t_ms, ms, self.temp, self.power)

    def duration_ms(self) -> int:
        return int(round(self.params.duration_s * 1000))

    def summary(self) -> dict[str, Any]:
        return {"params": self.record_params(), **self.record.summary(self.t_ms)}

    def record_params(self) -> dict[str, Any]:
        data = {k: getattr(self.params, k) for k in NUMBERS}
        return {**data, BAND: list(self.params.band_degc)}

    def progress_text(self) -> str:
        heater = f"heater {self.power:.0f} W" if self.power > 0 else "heater off"
        return f"room {self.temp:.2f} degC, {heater}"


class Record:
    """What the report says about a run: temperatures, time in the band, heater use."""

    def __init__(self, band: tuple[float, float]) -> None:
        self.band = band
        self.temps: list[float] = []
        self.in_band_ms = 0
        self.warm_at_ms: int | None = None  # when the room first reached the band
        self.warm_temps: list[float] = []
        self.energy_j = 0.0
        self.heater_on_ms = 0
        self.switch_ons = 0
        self.last_power = 0.0
        self.timeline: list[dict[str, float]] = []
        self.next_point_ms = 0  # when the timeline takes its next sample

    def in_band(self, temp: float) -> bool:
        return self.band[0] <= temp <= self.band[1]

    def sample(self, t_ms: int, temp: float, power: float) -> None:
        """One sample of the room's temperature, at the end of a step."""
        self.temps.append(temp)
        if self.warm_at_ms is None and self.in_band(temp):
            self.warm_at_ms = t_ms
        if self.warm_at_ms is not None:
            self.warm_temps.append(temp)
        if t_ms >= self.next_point_ms:
            point = {"t_s": t_ms / 1000, "temp_degc": round(temp, 4), "power_w": power}
            self.timeline.append(point)
            self.next_point_ms = (t_ms // TIMELINE_EVERY_MS + 1) * TIMELINE_EVERY_MS

    def step(self, t_ms: int, ms: int, temp: float, power: float) -> None:
        """A step of `ms` that ended at `t_ms`, the heater at `power` throughout."""
        self.energy_j += power * ms / 1000.0
        if power > 0:
            self.heater_on_ms += ms
            if self.last_power <= 0:
                self.switch_ons += 1
        self.last_power = power
        if self.in_band(temp):
            self.in_band_ms += ms
        self.sample(t_ms, temp, power)

    def summary(self, t_ms: int) -> dict[str, Any]:
        warm_s = None if self.warm_at_ms is None else self.warm_at_ms / 1000
        return {
            "temp_degc": _stats(self.temps),
            "band_degc": list(self.band),
            "warm_at_s": warm_s,
            "after_warm_up_degc": _stats(self.warm_temps) if self.warm_temps else None,
            "time_in_band_s": self.in_band_ms / 1000,
            "heater_energy_kwh": round(self.energy_j / 3.6e6, 6),
            "heater_on_s": self.heater_on_ms / 1000,
            "heater_switch_ons": self.switch_ons,
            "timeline_every_s": TIMELINE_EVERY_MS / 1000,
            "timeline": self.timeline,
        }


def _stats(temps: list[float]) -> dict[str, float]:
    return {
        "min": round(min(temps), 4),
        "max": round(max(temps), 4),
        "mean": round(sum(temps) / len(temps), 4),
    }
