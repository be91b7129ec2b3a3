"""Overrides: `--set PATH=VALUE` and `--grid PATH=V1,V2,...`, from text to a changed document.

A PATH names one value of the spec (or of the scenario) by dotted keys. It is read in one
of these forms, the first segment deciding which:

- `scenario.KEY...` — a key of the scenario file the job runs (`scenario.camera.dropout`);
- a top-level key of the spec (`agents`, `devices`, `plant`, `assumptions`, ...) — a path
  into the spec document as written, list items by index (`...transitions.0.blocks.2`);
- `SUB.period_ms`, `SUB.memory.FIELD` (its `init`), `SUB.KEY...` — in subsystem SUB
  (`AGENT.SUB` in a spec of several agents, as runs name it: `a2.c.period_ms`);
- `SUB.BEHAVIOUR.BLOCK.PARAM` — a `params` entry of the block named BLOCK (its `id`,
  `label`, or the function of its `call`) in that behaviour's transition functions;
  BEHAVIOUR `*` means every behaviour that has such a block;
- `DEVICE.KEY...` — in device DEVICE (`R1.period_ms`, `R1.params.fov_deg`).

A segment may be quoted ("regulator R") and `name[2]` is `name.2`. Values are YAML, so
`0.5`, `20`, `true`, `IDLE`, `[1, 0, 0]` and `{profile: constant, value: 0.08}` are all
values; a grid's values are the items of a YAML flow sequence, so lists nest.

Resolving never changes the user's document: `apply` returns a changed copy whose key and
value locations still point into the spec file, so the validator locates a bad override at
the value it replaced, with a hint naming the option.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import yaml

from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec.source import LocatedDoc, did_you_mean, parse_yaml
from redcube.spec.templates import plain

Path_ = tuple[str | int, ...]

SPEC_KEYS = ("redcube", "name", "description", "assumptions", "plant", "devices", "agents")
"""Top-level keys of a spec: a path starting with one of these is a path into the document."""
SUBSYSTEM_KEYS = (
    "kind",
    "period_ms",
    "period_reason",
    "symbol",
    "meaning",
    "memory",
    "inputs",
    "outputs",
    "behaviours",
)
SCENARIO = "scenario"
_SEGMENT = re.compile(r'"([^"]*)"|([^.\[\]"]+)|\[(\d+)\]')


@dataclass(frozen=True)
class Override:
    """One value to change: `option` is what the user wrote (`--set c1.period_ms=20`),
    `path` the user's PATH, `where` "spec" or "scenario", `targets` the document paths it
    resolved to (several for a `*` behaviour), `value` the parsed value."""

    option: str
    path: str
    where: str
    targets: tuple[Path_, ...]
    value: Any
    text: str  # the value as written, for labels


@dataclass(frozen=True)
class Axis:
    """One `--grid`: a PATH and the values it takes in turn."""

    option: str
    path: str
    values: tuple[Override, ...]


def _refuse(option: str, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic(Location(option), message, hint=hint)


def split_assignment(option: str, text: str) -> tuple[str, str]:
    """`PATH=VALUE` → (PATH, VALUE); a missing `=` or an empty side is refused."""
    path, eq, value = text.partition("=")
    path = path.strip()
    if not eq or not path:
        raise SpecError(
            [_refuse(f"{option} {text}", "expected PATH=VALUE", hint="e.g. c1.period_ms=20")]
        )
    if not value.strip():
        raise SpecError([_refuse(f"{option} {text}", f"no value given for {path}")])
    return path, value.strip()


def parse_path(option: str, text: str) -> list[str | int]:
    """The segments of a dotted PATH; digits are list indices."""
    segments: list[str | int] = []
    pos = 0
    expect_segment = True
    while pos < len(text):
        if text[pos] == "." and not expect_segment:
            pos += 1
            expect_segment = True
            continue
        match = _SEGMENT.match(text, pos)
        if match is None or (not expect_segment and match.group(3) is None):
            raise SpecError(
                [
                    _refuse(
                        f"{option} {text}",
                        f"cannot read the path at column {pos + 1}: {text[pos:]!r}",
                        hint='segments are separated by dots; quote one with spaces: "regulator R"',
                    )
                ]
            )
        quoted, bare, index = match.groups()
        if index is not None:
            segments.append(int(index))
        elif quoted is not None:
            segments.append(quoted)
        else:
            stripped = bare.strip()
            segments.append(int(stripped) if stripped.isdigit() else stripped)
        pos = match.end()
        expect_segment = False
    if expect_segment or not segments:
        raise SpecError([_refuse(f"{option} {text}", "the path is empty or ends with a dot")])
    return segments


def parse_value(option: str, text: str) -> Any:
    """A value written as YAML (one flow value)."""
    try:
        doc = parse_yaml(text, option)
    except SpecError as exc:
        raise SpecError([_refuse(option, f"the value is not YAML: {_first(exc)}")]) from None
    return doc.data


def parse_values(option: str, text: str) -> list[tuple[Any, str]]:
    """A grid's values: the items of the YAML flow sequence `[text]`, each with its text."""
    try:
        doc = parse_yaml(f"[{text}]", option)
    except SpecError as exc:
        raise SpecError(
            [
                _refuse(
                    option,
                    f"the values are not a YAML list: {_first(exc)}",
                    hint="separate values with commas: 0.4,0.6 (a list value in brackets)",
                )
            ]
        ) from None
    values = doc.data
    if not isinstance(values, list) or not values or any(v is None for v in values):
        raise SpecError([_refuse(option, "a grid needs one or more values, none empty")])
    texts = _item_texts(text, len(values))
    return list(zip(values, texts, strict=True))


def _item_texts(text: str, count: int) -> list[str]:
    """The text of each top-level item of a flow sequence (commas outside brackets)."""
    items, depth, quote, start = [], 0, "", 0
    for i, c in enumerate(text):
        if quote:
            if c == quote:
                quote = ""
        elif c in "\"'":
            quote = c
        elif c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        elif c == "," and depth == 0:
            items.append(text[start:i].strip())
            start = i + 1
    items.append(text[start:].strip())
    items = [t for t in items if t]
    if len(items) != count:  # an unusual flow sequence: fall back to the values' own text
        return [""] * count
    return items


def _first(exc: SpecError) -> str:
    return exc.diagnostics[0].message if exc.diagnostics else "invalid"


# -- resolving a PATH in the spec's data ------------------------------------------------------
def _subsystems(data: Any) -> dict[str, tuple[str, str, dict[str, Any]]]:
    """Subsystem key → (its agent, its name, its mapping), from the raw spec data. The key
    is the name a run speaks of it by (`ir.Subsystem.key`): its name when the spec has one
    agent, AGENT.NAME when it has several."""
    out: dict[str, tuple[str, str, dict[str, Any]]] = {}
    agents = data.get("agents") if isinstance(data, dict) else None
    agents = agents if isinstance(agents, dict) else {}
    multi = len(agents) > 1
    for agent, body in agents.items():
        subs = body.get("subsystems") if isinstance(body, dict) else None
        if isinstance(subs, dict):
            for name, sub in subs.items():
                if isinstance(sub, dict):
                    out.setdefault(f"{agent}.{name}" if multi else str(name), (agent, name, sub))
    return out


def _devices(data: Any) -> dict[str, Any]:
    devices = data.get("devices") if isinstance(data, dict) else None
    return devices if isinstance(devices, dict) else {}


def resolve(option: str, text: str, data: Any) -> tuple[str, tuple[Path_, ...]]:
    """Where PATH points: ("spec" | "scenario", document paths)."""
    segments = parse_path(option, text)
    head = segments[0]
    where = f"{option} {text}"
    if head == SCENARIO:
        if len(segments) < 2:
            raise SpecError([_refuse(where, "name a key of the scenario: scenario.KEY")])
        return "scenario", (tuple(segments[1:]),)
    if head in SPEC_KEYS:
        return "spec", (tuple(segments),)
    subsystems = _subsystems(data)
    devices = _devices(data)
    if isinstance(head, str) and head in subsystems:
        agent, name, sub = subsystems[head]
        base: Path_ = ("agents", agent, "subsystems", name)
        return "spec", _in_subsystem(where, head, sub, base, segments[1:])
    qualified = ".".join(map(str, segments[:2])) if len(segments) > 1 else None
    if qualified in subsystems:  # AGENT.SUB... in a spec of several agents
        agent, name, sub = subsystems[qualified]
        base = ("agents", agent, "subsystems", name)
        return "spec", _in_subsystem(where, qualified, sub, base, segments[2:])
    if isinstance(head, str) and head in devices:
        if len(segments) < 2:
            raise SpecError([_refuse(where, f"name a key of device {head}: {head}.period_ms")])
        return "spec", (("devices", head, *segments[1:]),)
    names = [*SPEC_KEYS, SCENARIO, *subsystems, *devices]
    raise SpecError(
        [
            _refuse(
                where,
                f"'{head}' is neither a subsystem, a device, '{SCENARIO}' nor a key of the spec",
                hint=did_you_mean(str(head), names)
                or "subsystems: " + ", ".join(subsystems) + "; devices: " + ", ".join(devices),
            )
        ]
    )


def _in_subsystem(
    where: str, name: str, sub: dict[str, Any], base: Path_, rest: list[str | int]
) -> tuple[Path_, ...]:
    behaviours = sub.get("behaviours") if isinstance(sub.get("behaviours"), dict) else {}
    if not rest:
        raise SpecError(
            [
                _refuse(
                    where,
                    f"say what to change in subsystem {name}",
                    hint=f"{name}.period_ms, {name}.memory.FIELD, {name}.BEHAVIOUR.BLOCK.PARAM",
                )
            ]
        )
    key = rest[0]
    if key == "memory" and len(rest) == 2:
        return (base + ("memory", rest[1], "init"),)
    if key in SUBSYSTEM_KEYS:
        return (base + tuple(rest),)
    if key == "*" or key in behaviours:
        return _block_params(where, name, behaviours, base, rest)
    raise SpecError(
        [
            _refuse(
                where,
                f"subsystem {name} has no key or behaviour '{key}'",
                hint=did_you_mean(str(key), [*SUBSYSTEM_KEYS, *behaviours])
                or "behaviours: " + ", ".join(behaviours),
            )
        ]
    )


def _block_params(
    where: str, name: str, behaviours: dict[str, Any], base: Path_, rest: list[str | int]
) -> tuple[Path_, ...]:
    if len(rest) < 3:
        raise SpecError(
            [
                _refuse(
                    where,
                    "a block parameter is SUB.BEHAVIOUR.BLOCK.PARAM",
                    hint="BLOCK is the block's id, label or function, e.g. "
                    "c1.Pick.tracking_regulator.gain",
                )
            ]
        )
    wanted, block, param = rest[0], rest[1], rest[2:]
    names = list(behaviours) if wanted == "*" else [str(wanted)]
    found: list[Path_] = []
    seen_blocks: set[str] = set()
    for behaviour in names:
        matches = []
        for ti, tr in enumerate(_items(behaviours.get(behaviour), "transitions")):
            for bi, b in enumerate(_items(tr, "blocks")):
                labels = _block_names(b)
                seen_blocks |= labels
                if str(block) in labels:
                    matches.append(("transitions", ti, "blocks", bi))
        if len(matches) > 1:
            listed = ", ".join(".".join(str(p) for p in m) for m in matches)
            raise SpecError(
                [
                    _refuse(
                        where,
                        f"'{block}' names {len(matches)} blocks of {name}.{behaviour}: {listed}",
                        hint="name it by its id or label, or give the whole path from 'agents'",
                    )
                ]
            )
        found += [base + ("behaviours", behaviour, *m, "params", *param) for m in matches]
    if not found:
        scope = f"{name}.{wanted}" if wanted != "*" else f"any behaviour of {name}"
        raise SpecError(
            [
                _refuse(
                    where,
                    f"no block '{block}' in {scope}",
                    hint=did_you_mean(str(block), seen_blocks)
                    or ("blocks: " + ", ".join(sorted(seen_blocks)) if seen_blocks else None),
                )
            ]
        )
    return tuple(found)


def _items(node: Any, key: str) -> list[Any]:
    value = node.get(key) if isinstance(node, dict) else None
    return value if isinstance(value, list) else []


def _block_names(block: Any) -> set[str]:
    if not isinstance(block, dict):
        return set()
    names = {str(block[k]) for k in ("id", "label") if block.get(k) is not None}
    call = block.get("call")
    if isinstance(call, str):
        names |= {call, call.rpartition(":")[2]}
    return names


# -- changing a document ------------------------------------------------------------------------
def set_value(data: Any, path: Path_, value: Any) -> str | None:
    """Set `path` in `data` to `value` (mappings on the way are made when missing);
    returns why it cannot be done, or None."""
    node = data
    for i, key in enumerate(path):
        last = i == len(path) - 1
        here = ".".join(str(p) for p in path[:i]) or "the top"
        if isinstance(node, dict):
            if isinstance(key, int):
                key = str(key)
            if last:
                node[key] = copy.deepcopy(value)
                return None
            if key not in node or node[key] is None:
                node[key] = {}
            node = node[key]
        elif isinstance(node, list):
            if not isinstance(key, int):
                return f"{here} is a list: give an item's index, not '{key}'"
            if not 0 <= key < len(node):
                return f"{here} has {len(node)} items: no index {key}"
            if last:
                node[key] = copy.deepcopy(value)
                return None
            node = node[key]
        else:
            return f"{here} is a single value ({_short(node)}): it has no '{key}'"
    return None


def _short(value: Any) -> str:
    text = json.dumps(value, default=str)
    return text if len(text) <= 40 else text[:37] + "..."


def apply(doc: LocatedDoc, overrides: Iterable[Override]) -> LocatedDoc:
    """A copy of the spec document with the spec overrides applied (locations kept)."""
    data = copy.deepcopy(doc.data)
    problems = []
    for o in overrides:
        if o.where != "spec":
            continue
        for target in o.targets:
            why = set_value(data, target, o.value)
            if why is not None:
                problems.append(_refuse(o.option, f"cannot set {o.path}: {why}"))
    if problems:
        raise SpecError(problems)
    return replace(doc, data=data)  # the same places, texts and instances


def apply_data(data: Any, overrides: Iterable[Override], where: str) -> Any:
    """A copy of plain data (a scenario's) with the overrides of `where` applied."""
    out = copy.deepcopy(data) if data is not None else {}
    problems = []
    for o in overrides:
        if o.where != where:
            continue
        for target in o.targets:
            why = set_value(out, target, o.value)
            if why is not None:
                problems.append(_refuse(o.option, f"cannot set {o.path}: {why}"))
    if problems:
        raise SpecError(problems)
    return out


def blame(
    diagnostics: Sequence[Diagnostic], doc: LocatedDoc, overrides: Iterable[Override]
) -> list[Diagnostic]:
    """The diagnostics, each at the place of an overridden value getting a hint naming the
    option that set it (a bad override is then obvious in the spec's own error)."""
    where: dict[Location, list[str]] = {}
    for o in overrides:
        if o.where != "spec":
            continue
        for target in o.targets:
            for key in (False, True):
                # plain: a message about an instance's body is located without the instance
                where.setdefault(plain(doc.locate(target, key=key)), []).append(o.option)
    out = []
    for d in diagnostics:
        options = list(dict.fromkeys(where.get(d.location, [])))
        if options and d.severity == "error":
            note = "the value here comes from " + ", ".join(options)
            d = Diagnostic(
                d.location, d.message, d.severity, f"{d.hint}; {note}" if d.hint else note
            )
        out.append(d)
    return out


# -- reading the options ------------------------------------------------------------------------
def read_sets(texts: Sequence[str], data: Any) -> list[Override]:
    """Every `--set` as an Override; all problems together."""
    out, problems = [], []
    for text in texts:
        try:
            path, value_text = split_assignment("--set", text)
            option = f"--set {path}={value_text}"
            where, targets = resolve("--set", path, data)
            out.append(
                Override(option, path, where, targets, parse_value(option, value_text), value_text)
            )
        except SpecError as exc:
            problems += exc.diagnostics
    if problems:
        raise SpecError(problems)
    return out


def read_grids(texts: Sequence[str], data: Any) -> list[Axis]:
    """Every `--grid` as an Axis of Overrides; all problems together."""
    out, problems = [], []
    for text in texts:
        try:
            path, values_text = split_assignment("--grid", text)
            option = f"--grid {path}={values_text}"
            where, targets = resolve("--grid", path, data)
            values = parse_values(option, values_text)
            texts_ = [t or _flow(v) for v, t in values]
            if len(set(map(_key, (v for v, _ in values)))) != len(values):
                raise SpecError([_refuse(option, "a value is listed twice")])
            out.append(
                Axis(
                    option,
                    path,
                    tuple(
                        Override(f"--grid {path}={t}", path, where, targets, v, t)
                        for (v, _), t in zip(values, texts_, strict=True)
                    ),
                )
            )
        except SpecError as exc:
            problems += exc.diagnostics
    if problems:
        raise SpecError(problems)
    return out


def check_distinct(sets: Sequence[Override], axes: Sequence[Axis]) -> None:
    """No two options may change the same value."""
    owner: dict[tuple[str, Path_], str] = {}
    problems = []
    firsts = [(o.option, o.where, o.targets) for o in sets]
    firsts += [(a.option, a.values[0].where, a.values[0].targets) for a in axes]
    for option, where, targets in firsts:
        for target in targets:
            for (w, other), by in owner.items():
                if w == where and (other[: len(target)] == target or target[: len(other)] == other):
                    problems.append(
                        _refuse(
                            option,
                            f"it changes the value that {by} changes",
                            hint="give each value once",
                        )
                    )
            owner[(where, target)] = option
    if problems:
        raise SpecError(problems)


def _flow(value: Any) -> str:
    return yaml.safe_dump(value, default_flow_style=True, width=1000).strip().removesuffix("...")


def _key(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


# -- what can be overridden -----------------------------------------------------------------------
def listing(data: Any) -> list[tuple[str, Any]]:
    """Every value of the spec worth varying, by its shortest PATH, with its value now:
    periods, memory fields' initial values, block parameters, device and plant parameters."""
    out: list[tuple[str, Any]] = []
    for name, (_, _, sub) in _subsystems(data).items():
        out.append((f"{name}.period_ms", sub.get("period_ms")))
        memory = sub.get("memory") if isinstance(sub.get("memory"), dict) else {}
        for field_name, f in memory.items():
            if isinstance(f, dict) and "init" in f:
                out.append((f"{name}.memory.{_quote(field_name)}", f["init"]))
        behaviours = sub.get("behaviours") if isinstance(sub.get("behaviours"), dict) else {}
        for behaviour, body in behaviours.items():
            blocks = [b for tr in _items(body, "transitions") for b in _items(tr, "blocks")]
            for block in blocks:
                params = block.get("params") if isinstance(block, dict) else None
                if not isinstance(params, dict):
                    continue
                label = _unique_name(block, blocks)
                for param, value in params.items():
                    out.append((f"{name}.{behaviour}.{_quote(label)}.{_quote(param)}", value))
    for name, device in _devices(data).items():
        if isinstance(device, dict):
            out.append((f"{name}.period_ms", device.get("period_ms")))
            params = device.get("params") if isinstance(device.get("params"), dict) else {}
            out += [(f"{name}.params.{_quote(k)}", v) for k, v in params.items()]
    plant = data.get("plant") if isinstance(data, dict) else None
    if isinstance(plant, dict) and isinstance(plant.get("params"), dict):
        out += [(f"plant.params.{_quote(k)}", v) for k, v in plant["params"].items()]
    return out


def _unique_name(block: dict[str, Any], blocks: list[Any]) -> str:
    """The block's function name when no other block of the behaviour has it, else its id
    or label."""
    names = [_block_names(b) for b in blocks]
    call = str(block.get("call", "")).rpartition(":")[2]
    for candidate in (call, block.get("id"), block.get("label")):
        if candidate and sum(str(candidate) in n for n in names) == 1:
            return str(candidate)
    return call


def _quote(segment: Any) -> str:
    text = str(segment)
    return text if re.fullmatch(r"[^.\[\]\"\s]+", text) else f'"{text}"'
