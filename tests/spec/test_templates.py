"""Templates and instances: expansion, substitution, located errors, limits, the schema."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from spec_corpus import GOOD
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.errors import SpecError
from redcube.spec import templates
from redcube.spec.load import check_doc, check_spec
from redcube.spec.source import parse_yaml
from redcube.spec.templates import InstanceLocation, expand

INSTANCES = GOOD / "instances.yaml"

COUNTER = """\
redcube: 1
name: counters
templates:
  counter:
    meaning: counts to a limit
    params:
      sub: {type: name, meaning: the subsystem's name}
      limit: {default: 5, meaning: where it stops}
      home: {type: pose, default: identity, meaning: a pose kept in memory}
    agent:
      meaning: counts to ${limit} in ${sub}
      subsystems:
        ${sub}:
          kind: control
          period_ms: 10
          memory:
            n: {type: int, init: 0}
            home: {type: pose, init: "${home}"}
            note: {type: int, init: 0, meaning: "$${sub} stays as written"}
          behaviours:
            Count:
              initial: n < ${limit}
              terminal: true
              transitions:
                - target: memory
                  set: {n: {value: 1}}
            Stop:
              initial: n >= ${limit}
              terminal: true
agents:
  one: {instance_of: counter, with: {sub: c}}
  two:
    instance_of: counter
    with: {sub: c, limit: 7, home: {xyz: [1, 2, 3], rpy: [0, 0, 0]}}
"""


def _expanded(text: str, file: str = "<string>") -> Any:
    return expand(parse_yaml(text, file))


def test_an_instance_is_its_template_s_body_with_the_values_put_in() -> None:
    doc = _expanded(COUNTER)
    assert "templates" not in doc.data
    one, two = doc.data["agents"]["one"], doc.data["agents"]["two"]
    assert one["meaning"] == "counts to 5 in c"
    c1, c2 = one["subsystems"]["c"], two["subsystems"]["c"]
    assert c1["behaviours"]["Count"]["initial"] == "n < 5"
    assert c2["behaviours"]["Stop"]["initial"] == "n >= 7"
    # a whole value keeps its type: the default text `identity`, a mapping given by `two`
    assert c1["memory"]["home"]["init"] == "identity"
    assert c2["memory"]["home"]["init"] == {"xyz": [1, 2, 3], "rpy": [0, 0, 0]}
    assert c1["memory"]["note"]["meaning"] == "${sub} stays as written"
    assert [(i.name, i.template) for i in doc.instances] == [("one", "counter"), ("two", "counter")]
    assert doc.instances[1].values == (
        ("sub", "c", True),
        ("limit", "7", True),
        ("home", '{"xyz": [1, 2, 3], "rpy": [0, 0, 0]}', True),
    )
    assert doc.instances[0].values[1:] == (("limit", "5", False), ("home", "identity", False))


def test_a_spec_without_templates_is_left_as_it_is() -> None:
    doc = parse_yaml("redcube: 1\nname: x\nagents: {}\n")
    assert expand(doc) is doc


def test_two_instances_of_one_agent_template_validate_and_talk() -> None:
    result = check_spec(INSTANCES)
    assert result.ok, [d.render(with_excerpt=False) for d in result.diagnostics]
    system = result.system
    assert system is not None
    assert list(system.agents) == ["a1", "a2"]
    assert set(system.devices) == {"L1", "L2"}
    assert system.subsystem("a2.c").period_ms == 40
    assert system.subsystem("a2.c").memory["count"].init == 100
    assert system.subsystem("a1.c").memory["count"].init == 0
    in_x = system.subsystem("a1.c").inputs["in_x"]
    assert (in_x.peer_agent, in_x.peer, in_x.peer_buffer) == ("a2", "c", "out_x")
    assert system.agents["a2"].meaning == "the second relay, slower"
    assert system.agents["a1"].meaning == "hands the count to a2"
    names = [(i.name, i.kind, i.template) for i in system.instances]
    assert names == [
        ("a1", "agent", "relay"),
        ("a1.ticker", "subsystem", "ticker"),
        ("a2", "agent", "relay"),
        ("a2.ticker", "subsystem", "ticker"),
    ]


def test_an_error_in_a_body_is_at_the_definition_and_names_each_instance(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(COUNTER.replace("set: {n: {value: 1}}", "set: {m: {value: 1}}"))
    result = check_spec(spec)
    errors = [d for d in result.errors if "no field 'm'" in d.message]
    assert len(errors) == 2
    line = COUNTER.splitlines().index("                  set: {n: {value: 1}}") + 1
    assert {(d.location.line, d.location.col) for d in errors} == {(line, 25)}
    one = COUNTER.splitlines().index("  one: {instance_of: counter, with: {sub: c}}") + 1
    assert f"in instance one ({spec}:{one}:3)" in errors[0].message
    assert f"in instance two ({spec}:{one + 1}:3)" in errors[1].message
    assert all(type(d.location) is not InstanceLocation for d in result.diagnostics)


def test_a_value_given_by_the_instance_is_located_where_it_is_written(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    text = COUNTER.replace("with: {sub: c}", "with: {sub: c, limit: 1e999}")
    spec.write_text(text)
    result = check_spec(spec)
    assert not result.ok
    d = result.errors[0]
    line = next(n for n, s in enumerate(text.splitlines(), 1) if "1e999" in s)
    assert (d.location.line, d.location.col) == (line, text.splitlines()[line - 1].index("1e") + 1)
    assert "out of range" in d.message


def test_a_bad_expression_after_substitution_is_in_the_template_line(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(COUNTER.replace("initial: n < ${limit}", "initial: n < ${limit} and q"))
    result = check_spec(spec)
    errors = [d for d in result.errors if "unknown name 'q'" in d.message]
    line = COUNTER.splitlines().index("              initial: n < ${limit}") + 1
    assert len(errors) == 2 and all(d.location.line == line for d in errors)


def test_subsystem_instances_and_template_devices() -> None:
    doc = expand(parse_yaml(INSTANCES.read_text(), str(INSTANCES)))
    assert doc.data["devices"]["L2"]["period_ms"] == 40
    assert doc.data["devices"]["L1"]["meaning"] == "the lamp of a2's partner"
    ticker = doc.data["agents"]["a2"]["subsystems"]["ticker"]
    assert ticker["outputs"]["y_c"]["to"] == "c.x_ticks" and ticker["period_ms"] == 10


def _refused(text: str, file: str = "<string>") -> list[str]:
    with pytest.raises(SpecError) as info:
        _expanded(text, file)
    return [d.render(with_excerpt=False) for d in templates.unfold(info.value.diagnostics)]


def test_self_instantiation_is_refused_with_the_chain() -> None:
    text = """\
redcube: 1
name: x
templates:
  a: {params: {}, agent: {instance_of: b}}
  b: {agent: {instance_of: a}}
agents:
  one: {instance_of: a}
"""
    (message,) = _refused(text)
    assert "<string>:5:28: error: template 'a' instantiates itself (a -> b -> a)" in message
    assert "(in instance one (<string>:7:3))" in message


def test_an_exponential_expansion_is_refused_quickly_and_located() -> None:
    # each agent: a body of 200 subsystem instances, each of a 40-node body: 2.4 M nodes
    sub = "{kind: control, period_ms: 1, behaviours: {" + ", ".join(
        f"B{i}: {{initial: x{i}, terminal: true}}" for i in range(10)
    ) + "}}"
    subs = ", ".join(f"s{i}: {{instance_of: s}}" for i in range(200))
    agents = "\n".join(f"  a{i}: {{instance_of: big}}" for i in range(300))
    text = (f"redcube: 1\nname: x\ntemplates:\n  s: {{subsystem: {sub}}}\n"
            f"  big: {{agent: {{subsystems: {{{subs}}}}}}}\nagents:\n{agents}\n")
    started = time.process_time()
    (message,) = _refused(text)
    assert time.process_time() - started < 30  # it stops at the limit, not at the end
    assert "more than 50000 nodes" in message or "more than 256 instances" in message
    assert message.startswith("<string>:")


def test_instances_beyond_the_limit_are_refused() -> None:
    agents = "\n".join(f"  a{i}: {{instance_of: t}}" for i in range(templates.MAX_INSTANCES + 1))
    text = ("redcube: 1\nname: x\ntemplates:\n  t: {agent: {subsystems: {c: {kind: control, "
            f"period_ms: 1, behaviours: {{B: {{initial: true, terminal: true}}}}}}}}}}}}\n"
            f"agents:\n{agents}\n")
    (message,) = _refused(text)
    assert f"<string>:{templates.MAX_INSTANCES + 6}:3: error: more than 256 instances" in message


LIB = """\
templates:
  counter:
    params:
      sub: {type: name, meaning: the subsystem's name}
    agent:
      subsystems:
        ${sub}:
          kind: control
          period_ms: 10
          behaviours:
            Run: {initial: true, terminal: true, transitions: [{target: memory, set: {n: x}}]}
"""


def test_a_template_from_another_file(tmp_path: Path) -> None:
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "counters.yaml").write_text(LIB)
    spec = tmp_path / "main.yaml"
    spec.write_text(
        "redcube: 1\nname: x\ntemplates:\n  count: {file: lib/counters.yaml, template: counter}\n"
        "agents:\n  one: {instance_of: count, with: {sub: c}}\n"
    )
    result = check_spec(spec)
    (d,) = result.errors  # the body's mistake, in the file that defines it
    assert Path(d.location.file) == tmp_path / "lib" / "counters.yaml"
    assert (d.location.line, d.location.col) == (11, LIB.splitlines()[10].index("n: x") + 1)
    assert f"in instance one ({spec}:6:3)" in d.message
    fixed = LIB.replace("set: {n: x}}]", "set: {}}]")
    (tmp_path / "lib" / "counters.yaml").write_text(fixed)
    assert check_spec(spec).ok


def test_template_files_stay_in_the_spec_s_folder_and_do_not_cycle(tmp_path: Path) -> None:
    (tmp_path / "outside.yaml").write_text(LIB)
    (tmp_path / "in").mkdir()
    spec = tmp_path / "in" / "main.yaml"
    head = "redcube: 1\nname: x\ntemplates:\n"
    spec.write_text(head + "  t: {file: ../outside.yaml}\nagents:\n  one: {instance_of: t}\n")
    (d,) = check_spec(spec).errors
    assert "must lie in the spec's folder or below it" in d.message and d.location.line == 4
    (tmp_path / "in" / "loop.yaml").write_text("templates:\n  t: {file: main.yaml}\n")
    spec.write_text(head + "  t: {file: loop.yaml}\nagents:\n  one: {instance_of: t}\n")
    messages = [d.message for d in check_spec(spec).errors]
    assert any("takes its templates from itself" in m for m in messages), messages


def test_the_schema_covers_templates_and_instances(tmp_path: Path) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    result = CliRunner().invoke(app, ["schema"])
    assert result.exit_code == 0
    validator = jsonschema.Draft202012Validator(json.loads(result.output))
    good = parse_yaml(INSTANCES.read_text()).data
    assert list(validator.iter_errors(good)) == []
    bad = parse_yaml(INSTANCES.read_text().replace("    with: {peer: a2,", "    wiht: {peer: a2,"))
    assert list(validator.iter_errors(bad.data))
    # a template's body is checked as what it stands for, ${...} allowed anywhere
    text = INSTANCES.read_text()
    typo = text.replace("      period_ms: ${period}\n      memory:\n        ticks",
                        "      perod_ms: ${period}\n      memory:\n        ticks")
    assert typo != text and list(validator.iter_errors(parse_yaml(typo).data))
    kind = text.replace("kind: virtual_receptor", "kind: virtual_receptr")
    assert list(validator.iter_errors(parse_yaml(kind).data))
    device = text.replace("        kind: real_effector\n", "        kind: real_efector\n")
    assert device != text and list(validator.iter_errors(parse_yaml(device).data))
    for spec in ("agent_a1.yaml", "two_arms.yaml"):
        path = GOOD.parent.parent.parent / "specs" / spec
        assert list(validator.iter_errors(parse_yaml(path.read_text()).data)) == []
    no_meaning = parse_yaml(INSTANCES.read_text().replace(
        "      start: {default: 0, type: int, meaning: the count it starts with}",
        "      start: {default: 0, type: int}"))
    assert list(validator.iter_errors(no_meaning.data))


def test_docs_list_the_instances_and_their_values(tmp_path: Path) -> None:
    out = tmp_path / "relays.md"
    result = CliRunner().invoke(app, ["docs", str(INSTANCES), "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "### Instances" in text
    assert "`a2`: an instance of the agent template `relay`" in text
    assert "`period` = `40`" in text
    assert "`start` = `0` (default)" in text
    assert "; its patch changes `subsystems.c.meaning` (added)." in text


# -- properties ----------------------------------------------------------------------------

_names = st.sampled_from(["p", "q", "r"])
_leaf_text = st.lists(
    st.one_of(st.sampled_from(["a", " ", ".", "x_1"]), _names.map(lambda n: "${" + n + "}")),
    max_size=4,
).map("".join)
_leaves = st.one_of(st.integers(-5, 5), st.booleans(), _leaf_text)
_bodies = st.recursive(
    _leaves,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(st.sampled_from(["k", "m", "${p}", "n_${q}"]), inner, max_size=3),
    ),
    max_leaves=12,
)
_defaults = st.fixed_dictionaries(
    {"p": st.sampled_from(["alpha", "b2"]), "q": st.sampled_from(["x", "y"]),
     "r": st.one_of(st.integers(-3, 3), st.lists(st.integers(0, 2), max_size=2))}
)


def _reference(value: Any, params: dict[str, Any]) -> Any:
    """Substitution as the reference says it, written independently of the module."""
    if isinstance(value, dict):
        return {_reference(k, params): _reference(v, params) for k, v in value.items()}
    if isinstance(value, list):
        return [_reference(v, params) for v in value]
    if isinstance(value, str):
        for name, v in params.items():
            if value == "${" + name + "}":
                return v
        for name, v in params.items():
            value = value.replace("${" + name + "}", json.dumps(v) if not isinstance(v, str)
                                  else v)
        return value
    return value


def _spec(body: Any, defaults: dict[str, Any]) -> str:
    params = {n: {"default": v, "meaning": "m"} for n, v in defaults.items()}
    return json.dumps({
        "redcube": 1, "name": "x",
        "templates": {"t": {"params": params, "agent": {"meaning": "m", "body": body}}},
        "agents": {"one": {"instance_of": "t"}},
    })


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_bodies, _defaults)
def test_all_defaults_give_the_body_with_the_defaults_put_in(body: Any, defaults: dict) -> None:
    text = _spec(body, defaults)
    try:
        doc = _expanded(text)
    except SpecError as exc:
        # the only refusals: two keys made equal, or a list put into a text or a key
        messages = " ".join(d.message for d in exc.diagnostics)
        assert "given twice" in messages or "whole value" in messages or "a key must" in messages
        return
    want = _reference(body, defaults)
    assert doc.data["agents"]["one"]["body"] == want
    again = _expanded(text)  # deterministic: the same data, the same places
    assert again.data == doc.data and again.value_locations == doc.value_locations
    assert expand(doc) is doc  # idempotent: an expanded spec has nothing left to expand
    # every expanded path is located
    def paths(value: Any, at: tuple) -> list[tuple]:
        out = [at]
        if isinstance(value, dict):
            for k, v in value.items():
                out += paths(v, (*at, k))
        elif isinstance(value, list):
            for i, v in enumerate(value):
                out += paths(v, (*at, i))
        return out
    for p in paths(doc.data["agents"]["one"], ("agents", "one")):
        assert p in doc.value_locations


@settings(max_examples=60, deadline=None)
@given(_bodies)
def test_a_body_without_parameters_is_copied_as_it_is(body: Any) -> None:
    text = _spec(body, {})
    if "${" in json.dumps(body):
        with pytest.raises(SpecError):
            _expanded(text)
        return
    assert _expanded(text).data["agents"]["one"]["body"] == body


def test_check_doc_expands_a_document_read_elsewhere() -> None:
    doc = parse_yaml(INSTANCES.read_text(), str(INSTANCES))
    assert check_doc(doc).ok


PATCHED = COUNTER.replace(
    "    with: {sub: c, limit: 7, home: {xyz: [1, 2, 3], rpy: [0, 0, 0]}}\n",
    """    with: {sub: c, limit: 7}
    patch:
      subsystems:
        c:
          memory:
            k: {type: int, init: 3}
            note: null
          behaviours:
            Count: {initial: n < k}
            Stop: {initial: n >= k}
""",
)


def test_a_patch_adds_replaces_and_removes(tmp_path: Path) -> None:
    doc = _expanded(PATCHED)
    c = doc.data["agents"]["two"]["subsystems"]["c"]
    assert set(c["memory"]) == {"n", "home", "k"}
    assert c["behaviours"]["Count"] == {
        "initial": "n < k", "terminal": True,
        "transitions": [{"target": "memory", "set": {"n": {"value": 1}}}],
    }
    assert "k" not in doc.data["agents"]["one"]["subsystems"]["c"]["memory"]
    assert doc.instances[1].patched == (
        ("subsystems.c.memory.k", "added"),
        ("subsystems.c.memory.note", "removed"),
        ("subsystems.c.behaviours.Count.initial", "replaced"),
        ("subsystems.c.behaviours.Stop.initial", "replaced"),
    )
    assert doc.instances[0].patched == ()
    # a patched value is located where the instance writes it
    line = PATCHED.splitlines().index("            Stop: {initial: n >= k}") + 1
    where = doc.value_locations[("agents", "two", "subsystems", "c", "behaviours", "Stop",
                                 "initial")]
    assert (where.line, type(where)) == (line, templates.Location)
    spec = tmp_path / "s.yaml"
    spec.write_text(PATCHED.replace("Stop: {initial: n >= k}", "Stop: {initial: n >= kk}"))
    (d,) = check_spec(spec).errors
    assert d.location.line == line and "unknown name 'kk'" in d.message
    assert "in instance" not in d.message
    spec.write_text(PATCHED)
    assert check_spec(spec).ok


def test_a_patch_that_removes_what_is_not_there_is_located() -> None:
    (message,) = _refused(PATCHED.replace("note: null", "nite: null"))
    line = PATCHED.splitlines().index("            note: null") + 1
    assert f"<string>:{line}:13: error: the patch of instance 'two' removes 'nite'" in message
    assert "did you mean 'note'?" in message


def test_a_campaign_overrides_the_values_of_an_instance_s_body() -> None:
    from redcube.campaign.job import _system
    from redcube.campaign.plan import CampaignRequest, make_plan

    plan = make_plan(CampaignRequest(INSTANCES, grids=("a2.c.period_ms=80,120",)))
    periods = sorted(s.subsystem("a2.c").period_ms for s in plan.systems.values())
    assert periods == [80, 120]
    assert all(s.instances and s.subsystem("a1.c").period_ms == 20
               for s in plan.systems.values())
    built = sorted(_system(job)[0].subsystem("a2.c").period_ms for job in plan.jobs)
    assert built == [80, 120]  # a worker reads the spec's text and expands it the same way
    with pytest.raises(SpecError) as info:
        make_plan(CampaignRequest(INSTANCES, sets=("a2.c.period_ms=0",)))
    (d,) = info.value.diagnostics
    assert "period_ms" in d.message and "(parameter period of instance a2, put at" in d.message
    assert d.hint is not None and "the value here comes from --set" in d.hint


def test_the_documented_limits_are_the_code_s() -> None:
    from redcube.spec import source

    text = (GOOD.parent.parent.parent / "docs" / "spec-reference.md").read_text()
    chars = f"{source.MAX_CHARS:,}".replace(",", " ")
    assert f"| characters of text, aliases expanded | {chars} |" in text
    assert f"| instances | {templates.MAX_INSTANCES} in a spec" in text
    nodes = f"{templates.MAX_EXPANDED_NODES:,}".replace(",", " ")
    assert f"| nodes once the instances are expanded | {nodes} |" in text
    assert f"| {templates.MAX_INSTANCE_DEPTH} deep |" in text
    chars = f"{templates.MAX_EXPANDED_CHARS:,}".replace(",", " ")
    assert f"| characters of the expanded instances' texts | {chars} |" in text
    assert f"| {templates.MAX_TEMPLATE_FILES} read for one spec" in text
    assert f"| {templates.MAX_PARAMS} per template |" in text


_junk = st.one_of(
    st.none(), st.booleans(), st.integers(-3, 3), st.floats(allow_nan=False),
    st.sampled_from(["", "${peer}", "${nope}", "$${x}", "${", "c.x_ticks", "a1", "relay",
                     "ticker", "identity", "${peer}.c.out_x"]),
    st.lists(st.integers(0, 2), max_size=2), st.just({}),
    st.just({"instance_of": "relay"}), st.just({"instance_of": "ticker", "with": {"to": 1}}),
)


def _mutate(data: Any, draw: Any) -> Any:
    """Replace, remove or add one node somewhere in `data`."""
    if not isinstance(data, (dict, list)) or not data or draw(st.integers(0, 5)) == 0:
        return draw(_junk)
    if isinstance(data, list):
        i = draw(st.integers(0, len(data) - 1))
        return [*data[:i], _mutate(data[i], draw), *data[i + 1:]]
    keys = list(data)
    key = draw(st.sampled_from(keys))
    out = dict(data)
    action = draw(st.integers(0, 4))
    if action == 0:
        del out[key]
    elif action == 1:
        out[draw(st.sampled_from(["with", "patch", "params", "devices", "x", "${peer}"]))] = (
            draw(_junk))
    else:
        out[key] = _mutate(data[key], draw)
    return out


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_a_mutated_spec_with_templates_gets_diagnostics_never_a_crash(data: Any) -> None:
    base = parse_yaml(INSTANCES.read_text(), str(INSTANCES)).data
    mutated = base
    for _ in range(data.draw(st.integers(1, 3))):
        mutated = _mutate(mutated, data.draw)
    doc = parse_yaml(json.dumps(mutated), str(INSTANCES))
    result = check_doc(doc)  # raises nothing; every problem is a located diagnostic
    assert all(type(d.location) is not InstanceLocation for d in result.diagnostics)
    assert all(d.location.line >= 1 for d in result.errors)


LISTS = COUNTER.replace(
    "    with: {sub: c, limit: 7, home: {xyz: [1, 2, 3], rpy: [0, 0, 0]}}\n",
    """    with: {sub: c, limit: 7}
    patch:
      subsystems:
        c:
          memory:
            m: {type: int, init: 0}
          behaviours:
            Count:
              transitions:
                0: {set: {n: {value: 2}}}
                append:
                  - target: memory
                    set: {m: n}
            Stop:
              transitions:
                append: [{target: memory, set: {m: {value: 0}}}]
""",
).replace(
    "            Stop:\n              initial: n >= ${limit}\n              terminal: true\n",
    "            Stop:\n              initial: n >= ${limit}\n              terminal: true\n"
    "              transitions:\n"
    "                - {target: memory, set: {n: {value: 9}}}\n"
    "                - {target: memory, set: {n: {value: 8}}}\n",
)


def test_a_patch_merges_into_list_items_and_appends(tmp_path: Path) -> None:
    doc = _expanded(LISTS)
    behaviours = doc.data["agents"]["two"]["subsystems"]["c"]["behaviours"]
    assert behaviours["Count"]["transitions"] == [
        {"target": "memory", "set": {"n": {"value": 2}}},
        {"target": "memory", "set": {"m": "n"}},
    ]
    assert [t["set"] for t in behaviours["Stop"]["transitions"]] == [
        {"n": {"value": 9}}, {"n": {"value": 8}}, {"m": {"value": 0}}]
    assert doc.instances[1].patched == (
        ("subsystems.c.memory.m", "added"),
        ("subsystems.c.behaviours.Count.transitions.0.set.n.value", "replaced"),
        ("subsystems.c.behaviours.Count.transitions.1", "added"),
        ("subsystems.c.behaviours.Stop.transitions.2", "added"),
    )
    # removing an item moves the next one up, with its places
    removed = LISTS.replace("                append: [{target: memory, set: {m: {value: 0}}}]",
                            "                0: null")
    doc = _expanded(removed)
    stop = doc.data["agents"]["two"]["subsystems"]["c"]["behaviours"]["Stop"]
    assert stop["transitions"] == [{"target": "memory", "set": {"n": {"value": 8}}}]
    line = removed.splitlines().index("                - {target: memory, set: {n: {value: 8}}}")
    where = doc.value_locations[("agents", "two", "subsystems", "c", "behaviours", "Stop",
                                 "transitions", 0, "set", "n", "value")]
    assert where.line == line + 1
    spec = tmp_path / "s.yaml"
    spec.write_text(LISTS)
    assert check_spec(spec).ok
    (message,) = _refused(LISTS.replace("                0: {set: {n: {value: 2}}}",
                                        "                5: {set: {n: {value: 2}}}"))
    assert "names item '5' of a list of 1" in message and "index, 0 to 0" in message


def test_a_column_in_a_text_with_values_put_in_is_the_column_as_written(
    tmp_path: Path,
) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(COUNTER.replace("initial: n < ${limit}", "initial: n < ${limit} and q"))
    errors = [d for d in check_spec(spec).errors if "unknown name 'q'" in d.message]
    line = "              initial: n < ${limit} and q"
    assert errors and {d.location.col for d in errors} == {line.index("q") + 1}
    # a mistake inside the value put in is at its ${
    spec.write_text(COUNTER.replace("with: {sub: c}", "with: {sub: c, limit: x}").replace(
        "limit: {default: 5,", "limit: {type: text, default: '5',").replace(
        "limit: 7,", "limit: '7',"))
    errors = [d for d in check_spec(spec).errors if "unknown name 'x'" in d.message]
    stop = "              initial: n >= ${limit}"
    assert {(d.location.line, d.location.col) for d in errors} == {
        (COUNTER.splitlines().index(text) + 1, text.index("$") + 1)
        for text in ("              initial: n < ${limit}", stop)
    }


def test_a_long_value_put_in_many_places_is_refused_at_the_bound() -> None:
    long = "x" * 200_000
    places = ", ".join(f"k{i}: \"a ${{p}}\"" for i in range(60))  # 60 texts of 200 000 chars
    text = (f"redcube: 1\nname: x\ntemplates:\n  t:\n    params: {{p: {{default: {long}, "
            f"meaning: m}}}}\n    agent: {{meaning: m, subsystems: {{{places}}}}}\n"
            "agents:\n" + "".join(f"  a{i}: {{instance_of: t}}\n" for i in range(2)))
    (message,) = _refused(text)
    assert f"texts expand to more than {templates.MAX_EXPANDED_CHARS} characters" in message
    whole = text.replace("\"a ${p}\"", "\"${p}\"")  # the same as whole values, copied
    (message,) = _refused(whole)
    assert "characters" in message
