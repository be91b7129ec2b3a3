"""Scenario files: the shipped ones load, defaults match, bad files give located errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.errors import SpecError
from redcube.plant import Scenario, load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "specs" / "scenarios"


def _errors(tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_scenario(path)
    return [d.render(with_excerpt=False) for d in info.value.diagnostics]


def test_default_file_equals_the_model_defaults() -> None:
    assert load_scenario(SCENARIOS / "default.yaml") == Scenario()


@pytest.mark.parametrize(
    "name", ["default", "belt_fast", "belt_slow", "distractors", "short", "faults"]
)
def test_shipped_scenarios_load_and_run(make_cell, name: str) -> None:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    assert any(c.target for c in scenario.cubes.colors)
    cell = make_cell(scenario)
    for _ in range(100):
        cell.step()
    assert len(cell.cubes) == 1 and cell.cubes[0].spawn_s == 0.0


def test_fast_and_slow_use_the_ends_of_the_ranges() -> None:
    fast = load_scenario(SCENARIOS / "belt_fast.yaml")
    slow = load_scenario(SCENARIOS / "belt_slow.yaml")
    assert (fast.belt.speed_mps.profile, fast.belt.speed_mps.value) == ("constant", 0.10)
    assert (slow.belt.speed_mps.profile, slow.belt.speed_mps.value) == ("constant", 0.05)
    assert fast.cubes.sizes_m == slow.cubes.sizes_m == [0.03, 0.06]


def test_the_faults_scenario_names_every_kind_at_a_rate() -> None:
    from redcube.plant.scenario import FAULT_KINDS

    faults = load_scenario(SCENARIOS / "faults.yaml").faults
    assert [name for name, _ in faults.kinds()] == list(FAULT_KINDS)
    assert all(kind.rate_per_min is not None and kind.at is None for _, kind in faults.kinds())


def test_distractors_add_reddish_non_targets() -> None:
    colors = {c.name: c for c in load_scenario(SCENARIOS / "distractors.yaml").cubes.colors}
    assert {"orange", "magenta", "pink"} <= set(colors)
    assert [n for n, c in colors.items() if c.target] == ["red"]


def test_typo_in_a_key_is_located_with_a_suggestion(tmp_path: Path) -> None:
    text = "seed: 3\nbelt:\n  sped_mps: {profile: constant, value: 0.07}\n"
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_scenario(path)
    (diag,) = info.value.diagnostics
    assert str(diag.location) == f"{path}:3:3"
    assert diag.message == "unknown key 'sped_mps'"
    assert diag.hint == "did you mean 'speed_mps'?"


def test_out_of_range_speed_is_located(tmp_path: Path) -> None:
    errors = _errors(tmp_path, "belt:\n  speed_mps: {profile: random_walk, min: 0.05, max: 0.5}\n")
    assert len(errors) == 1
    assert ":2:14: error: speed: 0.5 is outside the allowed range 0.01–0.2" in errors[0]


def test_every_bad_range_is_reported_at_its_value(tmp_path: Path) -> None:
    errors = _errors(tmp_path, "cubes:\n  size_m: [0.03, 0.08]\n  yaw_deg: [90, 0]\n")
    path = tmp_path / "bad.yaml"
    assert errors == [
        f"{path}:2:11: error: size_m: 0.08 is outside the allowed range 0.01–0.06",
        f"{path}:3:12: error: yaw_deg: min 90.0 is greater than max 0.0",
    ]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("belt:\n  speed_mps: {profile: constant}\n", "profile 'constant' needs 'value'"),
        ("cubes:\n  colors: []\n", "at least 1 item"),
        ("cubes:\n  size_m: [0.03, 0.05]\n  sizes_m: [0.03]\n", "either 'size_m'"),
        ("camera:\n  dropout: 1.5\n", "dropout: must be less than 1.0, not 1.5"),
        ("cubes:\n  colors:\n    - {name: red, rgb: [1, 0, 0], weight: 0}\n", "weight: must be more than 0.0, not 0"),
        ("duration_s: -1\n", "duration_s: must be more than 0.0, not -1"),
        ("belt:\n  speed_mps: {profile: zigzag}\n", "profile: Input should be"),
        # A scenario that checks must not break or stall the run.
        ("cubes:\n  colors:\n    - {name: red, rgb: [1, 0, 0], weight: .inf}\n", "finite"),
        ("cubes:\n  colors:\n    - {name: red, rgb: [1, 0, 0], weight: 1e300}\n", "at most"),
        ("belt:\n  speed_mps: {profile: sine, period_s: 1e-9}\n", "period_s: must be at least"),
        ("duration_s: '30'\n", "expected a number, got the text '30'"),
        ("seed: true\n", "expected a whole number, got the boolean true"),
    ],
)
def test_bad_values_are_reported_with_a_location(tmp_path: Path, text: str, message: str) -> None:
    errors = _errors(tmp_path, text)
    assert any(message in e for e in errors), errors
    prefix = f"{tmp_path / 'bad.yaml'}:"
    assert all(e.startswith(prefix) and e[len(prefix) :].split(":")[0].isdigit() for e in errors)


def test_typos_inside_a_list_item_and_at_the_top_are_both_reported(tmp_path: Path) -> None:
    text = (
        "cubes:\n  colors:\n    - {name: red, rgb: [1, 0, 0], targte: true}\n"
        "camra:\n  dropout: 0.1\n"
    )
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_scenario(path)
    found = [(str(d.location), d.message, d.hint) for d in info.value.diagnostics]
    assert found == [
        (f"{path}:3:35", "unknown key 'targte'", "did you mean 'target'?"),
        (f"{path}:4:1", "unknown key 'camra'", "did you mean 'camera'?"),
    ]
