"""specs/examples/thermostat.yaml and its plant room.py: the example of a user's own plant.

The run keeps the room in its band after warm-up, give or take the overshoot the loop's
delay allows; `Room` itself follows the closed-form solution of its model, is
deterministic for a seed, and refuses bad parameters where they are written.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.plants import Plant, PlantRequest, plant_for
from tests.conftest import SPECS

EXAMPLES = SPECS / "examples"
SPEC = EXAMPLES / "thermostat.yaml"
FILES = ("thermostat.yaml", "room.py", "thermostat_blocks.py")
BAND = (20.5, 21.5)
OVERSHOOT_DEGC = 0.2
"""How far past a threshold the room may go. A crossing reaches the heater at most 5 s
later (the smoothing lags about 1 s, the controller reads a reading 1 s old and decides
every 2 s, the effector acts within 1 s); in 5 s the room cools by at most 5 x 16 / 900 =
0.09 degC near 20.5 degC and warms by at most 5 x 8.5 / 900 = 0.05 degC near 21.5 degC. The
smoothed noise (0.05 degC / sqrt(3)) adds at most 4 sigma = 0.12 degC."""


def room_class() -> type[Plant]:
    """`Room`, found the way `redcube run` finds it: `room:Room` beside the spec."""
    return plant_for("room:Room", EXAMPLES)


def room(seed: int | None = 3, **params: Any) -> Any:
    return room_class()(PlantRequest(params=params, seed=seed))


def problems(**params: Any) -> list[Any]:
    return list(room_class().check(PlantRequest(params=params)))


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    path = tmp_path_factory.mktemp("thermostat") / "report.json"
    result = CliRunner().invoke(app, ["run", str(SPEC), "--report", str(path)])
    assert result.exit_code == 0, result.output
    return json.loads(path.read_text(encoding="utf-8"))


# -- the example run through the CLI --------------------------------------------------------
def test_the_spec_validates_clean() -> None:
    result = CliRunner().invoke(app, ["validate", str(SPEC)])
    assert result.exit_code == 0, result.output
    assert "valid: 1 agent, 3 subsystems, 10 behaviours, 1 block\n" in result.output
    assert "warning" not in result.output and "error" not in result.output


def test_the_run_lasts_the_plants_duration(report: dict[str, Any]) -> None:
    assert report["outcome"] == "duration" and report["sim_time_s"] == 2400.0
    assert report["seed"] == 1  # Room's default: the run was given no --seed
    assert report["wall_time_s"] < 10


def test_after_warm_up_the_room_stays_in_the_band(report: dict[str, Any]) -> None:
    plant = report["plant"]
    assert plant["model"] == "room:Room" and plant["band_degc"] == list(BAND)
    assert 300 < plant["warm_at_s"] < 600  # about 7 minutes at full power from 15 degC
    after = plant["after_warm_up_degc"]
    assert BAND[0] - OVERSHOOT_DEGC <= after["min"] and after["max"] <= BAND[1] + OVERSHOOT_DEGC
    assert BAND[0] < after["mean"] < BAND[1]
    late = [p for p in plant["timeline"] if p["t_s"] >= plant["warm_at_s"]]
    assert all(BAND[0] - OVERSHOOT_DEGC <= p["temp_degc"] <= BAND[1] + OVERSHOOT_DEGC for p in late)
    assert plant["time_in_band_s"] > 0.9 * (2400 - plant["warm_at_s"])


def test_the_heater_cycles(report: dict[str, Any]) -> None:
    plant = report["plant"]
    assert plant["heater_switch_ons"] >= 8
    late = [p for p in plant["timeline"] if p["t_s"] >= plant["warm_at_s"]]
    assert {p["power_w"] for p in late} == {0.0, 2000.0}
    assert plant["heater_energy_kwh"] == pytest.approx(plant["heater_on_s"] * 2000 / 3.6e6)
    picked = report["behaviours"]["c"]["selected"]
    assert picked["StartHeating"] >= 8 and picked["StopHeating"] >= 8


def test_the_timeline_is_sampled_every_10_s(report: dict[str, Any]) -> None:
    times = [p["t_s"] for p in report["plant"]["timeline"]]
    assert times == [10.0 * i for i in range(241)]


# -- Room itself ---------------------------------------------------------------------------
def closed_form(t_s: float, start: float, outside: float, tau: float, gain: float) -> float:
    """T(t) of dT/dt = (outside - T) / tau + gain, from T(0) = start."""
    steady = outside + tau * gain
    return steady + (start - steady) * math.exp(-t_s / tau)


@pytest.mark.parametrize("step_ms", [1, 250, 1000, 7000])
@pytest.mark.parametrize("power_w", [0.0, 1500.0])
def test_the_room_follows_the_closed_form(step_ms: int, power_w: float) -> None:
    plant = room(noise_degc=0.0, initial_degc=12.0, outside_degc=-3.0, tau_s=600.0)
    plant.actuate("H1", {"power": power_w})
    steps = 1_400_000 // step_ms if step_ms > 1 else 20_000
    for _ in range(steps):
        plant.advance(step_ms)
    t_s = steps * step_ms / 1000
    expected = closed_form(t_s, 12.0, -3.0, 600.0, power_w / 72_000.0)
    assert plant.temp == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert plant.sense("T1") == {"temp": pytest.approx(expected, rel=1e-9, abs=1e-9)}


def test_full_power_settles_where_the_model_says() -> None:
    plant = room(noise_degc=0.0)
    plant.actuate("H1", {"power": 2000.0})
    for _ in range(20):
        plant.advance(3_600_000)
    assert plant.temp == pytest.approx(5.0 + 900.0 * 2000.0 / 72_000.0)


def test_the_heater_is_clamped_and_refuses_nan() -> None:
    plant = room(heater_max_w=1000.0)
    plant.actuate("H1", {"power": 5000.0})
    assert plant.power == 1000.0
    plant.actuate("H1", {"power": -20.0})
    assert plant.power == 0.0
    with pytest.raises(ValueError, match="cannot give nan W"):
        plant.actuate("H1", {"power": float("nan")})


def test_energy_and_switch_ons_are_counted() -> None:
    plant = room()
    for power in (2000.0, 0.0, 1000.0, 1000.0):
        plant.actuate("H1", {"power": power})
        plant.advance(1_800_000)
    data = plant.summary()
    assert data["heater_energy_kwh"] == pytest.approx(1.0 + 0.5 + 0.5)
    assert data["heater_on_s"] == 5400.0 and data["heater_switch_ons"] == 2


def readings(plant: Any, n: int = 50) -> list[float]:
    out = []
    for _ in range(n):
        out.append(plant.sense("T1")["temp"])
        plant.advance(1000)
    return out


def test_the_same_seed_gives_the_same_readings() -> None:
    assert readings(room(seed=7)) == readings(room(seed=7))
    assert readings(room(seed=7)) != readings(room(seed=8))
    assert room(seed=None).seed == 1 and room(seed=0).seed == 0


def test_the_noise_has_the_asked_spread() -> None:
    plant = room(noise_degc=0.2, outside_degc=15.0)  # the room stays at 15 degC
    errors = [r - 15.0 for r in readings(plant, 4000)]
    mean = sum(errors) / len(errors)
    spread = math.sqrt(sum((e - mean) ** 2 for e in errors) / len(errors))
    assert abs(mean) < 0.02 and spread == pytest.approx(0.2, rel=0.05)


def test_the_spec_params_and_no_params_are_fine() -> None:
    assert problems() == []
    assert problems(tau_s=1200, band_degc=[19, 22.5], noise_degc=0) == []


@pytest.mark.parametrize(
    ("params", "path", "message", "hint"),
    [
        ({"tua_s": 600}, ("tua_s",), "the room has no parameter 'tua_s'", "did you mean 'tau_s'?"),
        ({"tau_s": float("nan")}, ("tau_s",), "tau_s must be finite, not nan", "tau_s: the"),
        ({"outside_degc": float("inf")}, ("outside_degc",), "must be finite, not inf", None),
        ({"tau_s": 0}, ("tau_s",), "tau_s is 0, outside (0, 1e+07]", None),
        ({"noise_degc": -0.1}, ("noise_degc",), "noise_degc is -0.1, outside [0, 10]", None),
        ({"initial_degc": 300}, ("initial_degc",), "is 300, outside [-50, 60]", None),
        ({"heater_max_w": True}, ("heater_max_w",), "must be a number, not bool", None),
        ({"heater_max_w": "2 kW"}, ("heater_max_w",), "must be a number, not str", None),
        ({"band_degc": [21.5, 20.5]}, ("band_degc",), "must rise: 21.5 is not below 20.5", None),
        ({"band_degc": [20.5]}, ("band_degc",), "must be a list of two temperatures", None),
        ({"band_degc": [20.5, None]}, ("band_degc", 1), "band_degc[1] must be a number", None),
    ],
)
def test_bad_params_are_problems_at_their_key(
    params: dict[str, Any], path: tuple[Any, ...], message: str, hint: str | None
) -> None:
    (problem,) = problems(**params)
    assert problem.path == ("plant", "params", *path)
    assert message in problem.message
    if hint is not None:
        assert problem.hint.startswith(hint)
    assert problem.key == (params.keys() == {"tua_s"})


def test_started_with_bad_params_it_refuses() -> None:
    with pytest.raises(ValueError, match="tau_s is -1"):
        room(tau_s=-1)


def test_a_bad_param_is_located_in_the_spec_when_the_run_starts(tmp_path: Path) -> None:
    """room.py's check() is code, which validate does not run; `redcube run` does, first."""
    for name in FILES:
        shutil.copy(EXAMPLES / name, tmp_path / name)
    spec = tmp_path / "thermostat.yaml"
    text = spec.read_text(encoding="utf-8")
    spec.write_text(text.replace("tau_s: 900.0", "tau_s: .nan"), encoding="utf-8")
    line = text.splitlines().index("    tau_s: 900.0") + 1
    checked = CliRunner().invoke(app, ["validate", str(spec)])
    assert checked.exit_code == 0 and "its check() runs when the spec runs" in checked.output
    report = tmp_path / "report.json"
    result = CliRunner().invoke(app, ["run", str(spec), "--report", str(report)])
    assert result.exit_code == 1
    assert f"thermostat.yaml:{line}:12: error: tau_s must be finite, not nan" in result.output
    assert "Traceback" not in result.output and not report.exists()
