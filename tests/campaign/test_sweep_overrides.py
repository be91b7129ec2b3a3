"""Override paths, values, seeds and the plan: each form resolves where docs/campaigns.md
says, and every bad one is refused with a located message before anything runs."""

from __future__ import annotations

import pytest

from redcube.campaign.overrides import apply, listing, parse_path, read_grids, read_sets
from redcube.campaign.plan import CampaignRequest, make_plan, parse_seeds
from redcube.cli.main import app
from redcube.errors import SpecError
from redcube.spec.source import load_yaml
from tests.conftest import SPECS

A1 = SPECS / "agent_a1.yaml"
THERMOSTAT = SPECS / "examples" / "thermostat.yaml"
TRAFFIC = SPECS / "examples" / "traffic_light.yaml"
COUNTER = SPECS / "examples" / "counter.yaml"
PICK = ("agents", "a1", "subsystems", "c1", "behaviours", "Pick", "transitions", 0, "blocks")


@pytest.fixture(scope="module")
def a1():
    return load_yaml(A1)


@pytest.mark.parametrize(
    ("path", "where", "target"),
    [
        ("c1.period_ms", "spec", ("agents", "a1", "subsystems", "c1", "period_ms")),
        ("c1.memory.k", "spec", ("agents", "a1", "subsystems", "c1", "memory", "k", "init")),
        (
            "c1.memory.k.meaning",
            "spec",
            ("agents", "a1", "subsystems", "c1", "memory", "k", "meaning"),
        ),
        ("c1.Pick.tracking_regulator.gain", "spec", (*PICK, 8, "params", "gain")),
        ('c1.Pick."regulator R".gain', "spec", (*PICK, 8, "params", "gain")),
        ("c1.Pick.redcube.agents.a1.grasp:grip.x", "spec", None),  # dots split the call
        ("R1.params.fov_deg", "spec", ("devices", "R1", "params", "fov_deg")),
        ("E1.period_ms", "spec", ("devices", "E1", "period_ms")),
        ("plant.params.x", "spec", ("plant", "params", "x")),
        (
            "agents.a1.subsystems.c1.period_ms",
            "spec",
            ("agents", "a1", "subsystems", "c1", "period_ms"),
        ),
        ("c1.behaviours.Pick.transitions[0].blocks[6]", "spec", (*PICK, 6)),
        ("scenario.camera.dropout", "scenario", ("camera", "dropout")),
        ("scenario.belt.speed_mps.value", "scenario", ("belt", "speed_mps", "value")),
    ],
)
def test_a_path_resolves_to_its_place(a1, path, where, target):
    if target is None:
        with pytest.raises(SpecError):
            read_sets([f"{path}=1"], a1.data)
        return
    (o,) = read_sets([f"{path}=1"], a1.data)
    assert (o.where, o.targets) == (where, (target,))


def test_a_star_behaviour_sets_the_block_in_every_behaviour_that_has_it(a1):
    (o,) = read_sets(["c1.*.around_the_base.max_turn_rad=0.3"], a1.data)
    assert {t[5] for t in o.targets} == {"Pick", "Place"}
    changed = apply(a1, [o])
    for t in o.targets:
        node = changed.data
        for key in t:
            node = node[key]
        assert node == 0.3
    assert a1.data["agents"]["a1"]["subsystems"]["c1"]["period_ms"] == 10  # the original stays


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("0.5", 0.5),
        ("20", 20),
        ("true", True),
        ("IDLE", "IDLE"),
        ("[1, 0, 0]", [1, 0, 0]),
        ("{profile: constant, value: 0.08}", {"profile": "constant", "value": 0.08}),
    ],
)
def test_values_are_yaml(a1, text, value):
    (o,) = read_sets([f"c1.memory.k={text}"], a1.data)
    assert o.value == value


def test_grid_values_are_a_flow_list_and_lists_nest(a1):
    (axis,) = read_grids(["c1.memory.track_p=[0, 0, 0],[1, 2, 3]"], a1.data)
    assert [o.value for o in axis.values] == [[0, 0, 0], [1, 2, 3]]
    assert [o.text for o in axis.values] == ["[0, 0, 0]", "[1, 2, 3]"]


@pytest.mark.parametrize(
    ("option", "text", "says"),
    [
        ("--set", "c1.period_ms", "expected PATH=VALUE"),
        ("--set", "c1.period_ms=", "no value given"),
        ("--set", "=3", "expected PATH=VALUE"),
        ("--set", "c9.period_ms=3", "neither a subsystem"),
        ("--set", "c1=3", "say what to change in subsystem c1"),
        ("--set", "c1.Pikc.tracking_regulator.gain=3", "did you mean 'Pick'"),
        ("--set", "c1.Pick.no_such_block.gain=3", "no block 'no_such_block'"),
        ("--set", "c1.Pick.gain=3", "SUB.BEHAVIOUR.BLOCK.PARAM"),
        ("--set", "c1.period_ms=[1,", "not YAML"),
        ("--set", "c1..period_ms=3", "cannot read the path"),
        ("--set", "R1=3", "name a key of device R1"),
        ("--set", "scenario=3", "scenario.KEY"),
        ("--grid", "c1.period_ms=10,10", "listed twice"),
        ("--grid", "c1.period_ms=10,,20", "not a YAML list"),
    ],
)
def test_a_bad_override_is_refused_at_the_option(a1, option, text, says):
    read = read_sets if option == "--set" else read_grids
    with pytest.raises(SpecError) as exc:
        read([text], a1.data)
    (d,) = exc.value.diagnostics
    assert d.location.file.startswith(option) and says in d.render(), d.render()


@pytest.mark.parametrize(
    ("text", "seeds"),
    [("7", [7]), ("1-4", [1, 2, 3, 4]), ("1,5,9", [1, 5, 9]), ("1-2, 10-11", [1, 2, 10, 11])],
)
def test_seeds(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("4-1", "runs backwards"),
        ("a", "cannot read 'a'"),
        ("-3", "cannot read '-3'"),
        ("1-3,2", "seed 2 is listed twice"),
        ("1-200000", "more than"),
        ("", "cannot read"),
    ],
)
def test_bad_seeds_are_refused(text, says):
    with pytest.raises(SpecError) as exc:
        parse_seeds(text)
    assert says in exc.value.diagnostics[0].message


def test_a_bad_value_is_located_at_the_value_it_replaced_with_the_option_named():
    with pytest.raises(SpecError) as exc:
        make_plan(CampaignRequest(THERMOSTAT, grids=("c.period_ms=2000,0",)))
    (d,) = [d for d in exc.value.diagnostics if d.severity == "error"]
    line = THERMOSTAT.read_text().splitlines()[d.location.line - 1]
    assert d.location.file == str(THERMOSTAT) and "period_ms: 2000" in line
    assert "--grid c.period_ms=0" in (d.hint or "") and "c.period_ms=0" in d.message


def test_an_unknown_param_is_refused_by_the_spec_check():
    with pytest.raises(SpecError) as exc:
        make_plan(CampaignRequest(THERMOSTAT, sets=("thermo.Smooth.smooth.beta=0.3",)))
    text = "\n".join(d.render() for d in exc.value.diagnostics)
    assert "beta" in text and str(THERMOSTAT) in text


def test_two_options_may_not_change_the_same_value():
    with pytest.raises(SpecError) as exc:
        make_plan(
            CampaignRequest(
                THERMOSTAT,
                sets=("c.period_ms=1000",),
                grids=("agents.thermostat.subsystems.c.period_ms=2000,4000",),
            )
        )
    assert (
        "changes the value that --set c.period_ms=1000 changes" in exc.value.diagnostics[0].message
    )


def test_the_plan_is_the_cross_product_with_keys_and_labels():
    plan = make_plan(
        CampaignRequest(
            THERMOSTAT,
            seeds="1-3",
            grids=("thermo.Smooth.smooth.alpha=0.3,0.7", "c.period_ms=1000,2000"),
        )
    )
    assert len(plan.jobs) == 12 and len(plan.variants) == 4
    assert plan.jobs[0].key == "none/alpha=0.3,period_ms=1000/seed-1"
    assert len({j.key for j in plan.jobs}) == 12
    assert len({j.fingerprint for j in plan.jobs}) == 12
    assert plan.columns == ("thermo.Smooth.smooth.alpha", "c.period_ms")
    assert "c step / thermo step = 2" in plan.variants[1].facts


def test_a_scenario_override_is_checked_against_the_plant():
    with pytest.raises(SpecError) as exc:
        make_plan(CampaignRequest(TRAFFIC, sets=("scenario.devices.B1.pressed.initial=maybe",)))
    text = exc.value.diagnostics[0].render()
    assert "traffic_light.yaml with --set scenario.devices.B1.pressed.initial=maybe" in text


@pytest.mark.parametrize(
    ("request_", "says"),
    [
        (CampaignRequest(A1, scenarios=(SPECS / "scenarios" / "nope.yaml",)), "not found"),
        (CampaignRequest(A1, scenarios=(SPECS / "scenarios",)), "not a file"),
        (CampaignRequest(COUNTER, scenarios=(SPECS / "scenarios" / "short.yaml",)), "no plant"),
        (CampaignRequest(THERMOSTAT, sets=("scenario.x=1",)), "reads no scenario"),
        (CampaignRequest(A1, duration_s=0), "must be > 0"),
        (CampaignRequest(SPECS / "nope.yaml"), "spec file not found"),
    ],
)
def test_bad_campaigns_are_refused_before_anything_runs(request_, says):
    with pytest.raises(SpecError) as exc:
        make_plan(request_)
    assert any(says in d.message for d in exc.value.diagnostics), exc.value.diagnostics


def test_a_path_is_split_by_dots_and_brackets():
    assert parse_path("--set", 'a.b[2]."c d".3') == ["a", "b", 2, "c d", 3]


@pytest.mark.parametrize("spec", [A1, THERMOSTAT, TRAFFIC], ids=lambda p: p.stem)
def test_every_listed_path_resolves_to_the_value_it_shows(spec):
    doc = load_yaml(spec)
    listed = listing(doc.data)
    assert len(listed) >= 10
    for path, value in listed:
        (o,) = read_sets([f"{path}=0"], doc.data)
        (target,) = o.targets
        node = doc.data
        for key in target:
            node = node[key]
        assert node == value, path


def test_the_paths_command_lists_them(runner):
    result = runner.invoke(app, ["sweep", "paths", str(THERMOSTAT)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert "thermo.Smooth.smooth.alpha=0.5" in lines and "c.period_ms=2000" in lines
    assert "plant.params.band_degc=[20.5, 21.5]" in lines
