"""Format-aware mutations of the shipped specs and scenarios, for the fuzzer.

A mutant starts from a file redcube ships (a spec of `specs/`, a conveyor-cell scenario of
`specs/scenarios/`, a scripted-plant scenario) and is damaged at two levels:

- the YAML tree: the file is read as plain data, then a key is deleted or renamed (to a
  near miss, to junk, to a reserved word), a value retyped (int, text, bool, list, mapping,
  null, float, `.nan`, `.inf`, `1e999`, a 50-digit number written plainly, very long text,
  deep nesting), enlarged (vector sizes, image shapes, periods, enum values, lists
  repeated), a subtree duplicated under a new name or moved elsewhere, a condition
  injected with code (`__import__`, attribute access, hundreds of `not`, unicode, long
  numbers), a binding pointed at `os:system`, a private or a trap module, a scenario or CSV
  path at an odd place (absolute, `..`, NUL, 300 characters, a directory, a FIFO, a
  symlink out or into a loop); then it is written back as YAML text in one of several
  styles;
- the text: bytes flipped, the file truncated, YAML syntax inserted (anchors and aliases,
  `!!python/object` and other tags, merge keys, tabs, byte-order marks, CRLF and the other
  YAML line breaks, NUL bytes, invalid UTF-8, directives, deep brackets), lines deleted,
  duplicated or re-indented.

Every choice goes through a `Chooser`, so the same mutations serve Hypothesis (`mutants()`,
shrinkable) and a plain seeded loop (`RandomChooser(random.Random(seed))`, as
`benchmarks/fuzz.py` runs them for as long as it is told).
"""

from __future__ import annotations

import copy
import math
import random
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TypeVar

import yaml

from redcube.spec.types import FIELD_KINDS

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
HERE = Path(__file__).resolve().parent
SEEDS = HERE / "seeds"

T = TypeVar("T")

# -- the files mutants start from ----------------------------------------------------------

GOOD = ROOT / "tests" / "spec" / "good"

SPEC_SEEDS = {
    "agent_a1.yaml": SPECS / "agent_a1.yaml",
    "counter.yaml": SPECS / "examples" / "counter.yaml",
    "thermostat.yaml": SPECS / "examples" / "thermostat.yaml",
    "traffic_light.yaml": SPECS / "examples" / "traffic_light.yaml",
    "token_ring.yaml": SPECS / "examples" / "token_ring.yaml",
    "two_counters.yaml": GOOD / "two_counters.yaml",
    "instances.yaml": GOOD / "instances.yaml",
    "from_file.yaml": SEEDS / "from_file.yaml",
    "two_arms.yaml": SEEDS / "two_arms.yaml",
}
"""The shipped specs, by the name they get in a workspace (all in its top folder): the
examples, two systems of several agents with inter-agent buffers (token_ring, two_counters),
two of templates and instances (instances: agent and subsystem templates of the spec;
from_file: a template of `lib/counters.yaml` and one of its own), and a conveyor cell of two
arms and two cameras whose scenario has faults (two_arms)."""

SCENARIO_SEEDS = {p.name: p for p in sorted((SPECS / "scenarios").glob("*.yaml"))}
FAULTS_SEED = SEEDS / "faults_all.yaml"
LIBRARY_SEED = SEEDS / "lib" / "counters.yaml"

COMPANIONS = {
    "agent_a1.yaml": ("scenarios/default.yaml", SCENARIO_SEEDS["default.yaml"]),
    "traffic_light.yaml": (
        "scenarios/traffic_light.yaml",
        SPECS / "examples" / "scenarios" / "traffic_light.yaml",
    ),
    "two_arms.yaml": ("scenarios/faults_all.yaml", FAULTS_SEED),
    "from_file.yaml": ("lib/counters.yaml", LIBRARY_SEED),
}
"""The file each spec names (relative to the workspace: its scenario, its template file) and
the seed it is made from, mutated with the spec intact."""

CONVEYOR_SEEDS = {**SCENARIO_SEEDS, FAULTS_SEED.name: FAULTS_SEED}
"""The conveyor cell's scenarios, read by `redcube.plant.scenario.load_scenario`: the
shipped ones, and one with every kind of fault (some at given times, some at a rate)."""

EXTRA_FILES = {"lib/counters.yaml": LIBRARY_SEED}
"""Other files the seeds need in the workspace (relative to it)."""

SCRIPTED_SEEDS = {
    "traffic_light.yaml": SPECS / "examples" / "scenarios" / "traffic_light.yaml",
    "all_kinds.yaml": SEEDS / "all_kinds.yaml",
}
"""Scenarios of the scripted plant: the traffic light's, and one with every timeline kind
(for the devices of `SCRIPTED_DEVICES`)."""

CSV_SEED = SEEDS / "levels.csv"
"""The CSV file `all_kinds.yaml` reads (copied beside the scenarios)."""

TARGETS = ("spec", "companion", "conveyor", "scripted", "csv")


@dataclass
class Mutant:
    """One damaged file and how it was made.

    `target` says what reads it: `spec` and `companion` (a spec's scenario, the spec left
    intact) are checked as the spec `spec`; `conveyor` is a conveyor-cell scenario for
    `load_scenario`; `scripted` a scripted-plant scenario and `csv` the CSV file it reads,
    for `ScriptedPlant.check`. `file` is where it goes in the workspace.
    """

    target: str
    seed: str
    file: str
    data: bytes
    spec: str | None = None
    ops: list[str] = field(default_factory=list)

    def describe(self) -> str:
        return f"{self.target} {self.seed} -> {self.file}: " + "; ".join(self.ops)


# -- choices -------------------------------------------------------------------------------


class Chooser(Protocol):
    """Where a mutation's choices come from."""

    def below(self, n: int) -> int:
        """A whole number from 0 to n - 1 (n ≥ 1)."""
        ...


class RandomChooser:
    """Choices from a seeded `random.Random`: the same seed, the same mutant."""

    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    def below(self, n: int) -> int:
        return self.rng.randrange(n) if n > 1 else 0


class HypothesisChooser:
    """Choices drawn by Hypothesis (so a failing mutant shrinks)."""

    def __init__(self, draw: Callable[[Any], Any]) -> None:
        self.draw = draw

    def below(self, n: int) -> int:
        from hypothesis import strategies as st

        return self.draw(st.integers(0, n - 1)) if n > 1 else 0


def pick(ch: Chooser, items: Sequence[T]) -> T:
    return items[ch.below(len(items))]


def chance(ch: Chooser, percent: int) -> bool:
    return ch.below(100) < percent


# -- values a mutation writes ---------------------------------------------------------------


@dataclass(frozen=True)
class Raw:
    """YAML text written as is in place of a value (`1e999`, `0x10`, `!!python/...`)."""

    text: str


INT_EDGES = [0, -1, 1, 2, 7, 2**31, 2**63 - 1, 2**63, -(2**63) - 1, 10**19, 3_600_001, 4097, 8193]
FLOAT_EDGES = [0.5, -0.0, 1e-300, 5e-324, 1e308, -1e308, math.nan, math.inf, -math.inf, 0.1]
RAW_NUMBERS = [
    "1" + "0" * 50,
    "-" + "9" * 45,
    "1" + "0" * 39,
    "1e999",
    "-1e999",
    "1.0e999",
    "1e-999",
    ".inf",
    "-.Inf",
    ".NaN",
    "0x10",
    "0o17",
    "0b101",
    "010",
    "08",
    "1_000",
    "1:30",
    "-1:30:00",
    "+12",
    ".5",
    "1e5",
    "1E+05",
    "2001-12-14",
    "2001-12-14t21:59:43.10-05:00",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775809",
    "18446744073709551616",
]
RAW_YAML = [
    "!!python/object/apply:os.system ['touch PWNED_TAG']",
    "!!python/object/new:subprocess.Popen [['touch', 'PWNED_TAG']]",
    "!!python/name:os.system",
    "!!python/tuple [1, 2]",
    "!!binary aGVsbG8=",
    "!!set {a, b}",
    "!!omap [a: 1, b: 2]",
    "!!timestamp 2001-12-14",
    "!!int '99999999999999999999999999999999999999999999999999'",
    "!!int '0x7fffffffffffffffff'",
    "!!float '1e999'",
    "!!float 'nan'",
    "!!int '1e5'",
    "!!str 10",
    "!!bool 'yes'",
    "!!null ''",
    "!custom value",
    "!<tag:yaml.org,2002:str> x",
    "!<tag:example.com,2000:app/foo> x",
    "*undefined_alias",
    "&anchor_only",
    "<<",
    "=",
    "[" * 99 + "]" * 99,
    "[" * 101 + "]" * 101,
    "{a: " * 60 + "1" + "}" * 60,
    "[[[[",
    "{,}",
    "?",
    "- - - -",
    "'unterminated",
    '"\\x00\\uDFFF"',
    '"\\ud83d"',
    "|",
    "yes",
    "off",
    "NO",
    "~",
    "null",
    "Null",
]
STRINGS = [
    "",
    " ",
    "x",
    "10",
    "1.5",
    "true",
    "false",
    "null",
    "identity",
    "memory",
    "FREE",
    "c.cmd",
    "a.b.c",
    "ñame",
    "名前",
    "🙂",
    "\u202eevil",
    "a\x00b",
    "\x1b[31mred",
    "line\nbreak",
    "tab\there",
    "\u2028",
    "\\",
    "%s%n",
    "{value}",
    "${HOME}",
    "../../etc/passwd",
    "x" * 300,
    "x" * 2001,
    "x" * 20_000,
]


def deep(depth: int, leaf: Any = 1) -> Any:
    """A list nested `depth` deep."""
    out: Any = leaf
    for _ in range(depth):
        out = [out]
    return out


def junk(ch: Chooser, depth: int = 0) -> Any:
    """A value of any type, edge cases favoured."""
    kind = ch.below(11 if depth < 2 else 7)
    if kind == 0:
        return None
    if kind == 1:
        return bool(ch.below(2))
    if kind == 2:
        return pick(ch, INT_EDGES)
    if kind == 3:
        return pick(ch, FLOAT_EDGES)
    if kind == 4:
        return pick(ch, STRINGS)
    if kind == 5:
        return Raw(pick(ch, RAW_NUMBERS))
    if kind == 6:
        return Raw(pick(ch, RAW_YAML))
    if kind == 7:
        return [junk(ch, depth + 1) for _ in range(ch.below(4))]
    if kind == 8:
        return {pick(ch, KEY_JUNK + RESERVED): junk(ch, depth + 1) for _ in range(ch.below(3))}
    if kind == 9:
        return deep(pick(ch, [20, 99, 100, 101, 300]))
    return {"value": junk(ch, depth + 1)}


KEY_JUNK = [
    "",
    " ",
    "1",
    "-",
    "x y",
    "ñ",
    "🙂",
    "a" * 300,
    "__init__",
    "__class__",
    "<<",
    "~",
    "null",
    "true",
    "on",
    "None",
    "0",
    "1e5",
    "a.b",
    "a:b",
    "#",
    "_",
    "\t",
]
RESERVED = [
    "memory",
    "steps",
    "t",
    "new",
    "not",
    "and",
    "or",
    "true",
    "false",
    "identity",
    "redcube",
    "agents",
    "class",
    "import",
    "lambda",
    "__import__",
    "self",
    "if",
    "value",
    "period_ratio",
    "from",
    "to",
    "in",
    "out",
    "kind",
    "type",
]


def near_miss(ch: Chooser, key: str) -> str:
    """A typo of `key`: a letter dropped, doubled, swapped or changed, or its case."""
    if not key:
        return "x"
    i = ch.below(len(key))
    how = ch.below(6)
    if how == 0:
        return key[:i] + key[i + 1 :] or "x"
    if how == 1:
        return key[:i] + key[i] + key[i:]
    if how == 2 and len(key) > 1:
        j = min(i + 1, len(key) - 1)
        chars = list(key)
        chars[i], chars[j] = chars[j], chars[i]
        return "".join(chars)
    if how == 3:
        return key.upper() if key != key.upper() else key.lower()
    if how == 4:
        return key + "s"
    return key[:i] + pick(ch, list("aeiouxz_1-")) + key[i + 1 :]


CONDITION_INJECTIONS = [
    "__import__('os').system('touch PWNED_EXPR')",
    "__import__",
    "x_s.__class__",
    "mode.__class__.__mro__",
    "().__class__.__bases__[0].__subclasses__()",
    "open('PWNED_EXPR', 'w')",
    "eval('1')",
    "exec('x = 1')",
    "lambda: 1",
    "[x for x in range(10 ** 9)]",
    "2 ** 10 ** 10 > 1",
    "9" * 5000 + " > 1",
    "1" + "0" * 40 + " > 0",
    "1" + "0" * 19 + " > 0",
    "9223372036854775808 > 0",
    "1e999 > 0",
    "-1e999 < 0",
    "-(1e999) < 0",
    "+1e999 > 0",
    "- 1e999 > steps",
    "-9223372036854775809 < 0",
    "-9223372036854775808 < 0",
    "--1 > 0",
    "-0x10 < 1",
    "-.5 < 0",
    "1e-400 == 0",
    "t > 1e308 and t < -1e308",
    "steps > 9223372036854775807",
    "1e308 * 10 > 1",
    "0.1e-400 == 0",
    ".5 > 0",
    "0x10 > 1",
    "1_0 > 1",
    "not " * 500 + "true",
    "not " * 20 + "true",
    "(" * 200 + "true" + ")" * 200,
    "(" * 2000,
    "true and " * 400 + "true",
    " < ".join(["1"] * 300),
    "new(" * 50 + "x" + ")" * 50,
    "new()",
    "new(x, y)",
    "steps >= -1",
    "t > 1e400",
    "ｍｏｄｅ == COOL",
    "mode == ＣＯＯＬ",
    "mode == 'COOL'",
    'mode == "COOL"',
    "mode is COOL",
    "mode in [COOL]",
    "mode == COOL if true else false",
    "f'{1}' == 1",
    "b'x' == 1",
    "True",
    "None",
    "...",
    "(mode := 1)",
    "x_s.temp.real > 1",
    "a" * 2001,
    "🙂 > 1",
    "\u202emode == COOL",
    "mode\x00 == COOL",
    "mode == COOL # comment",
    "mode == COOL\n and true",
    "\\",
    "'",
    '"',
    "",
    " ",
    "1 > 0 > -1",
    "steps",
    "t",
    "not",
    "and",
    "1",
    "1.5",
    "true == false",
    "new(steps)",
    "steps.x",
    "x.y.z > 1",
    "mode.COOL",
    "new(x_s) and new(x_s) and new(x_s)",
    "steps == steps",
    "t < t",
    "steps * 2 > 1",
    "-steps > 1",
    "abs(steps) > 1",
]
BINDINGS = [
    "os:system",
    "subprocess:run",
    "subprocess:Popen",
    "builtins:eval",
    "builtins:__import__",
    "importlib:import_module",
    "sys:exit",
    "pathlib:Path",
    "shutil:rmtree",
    "redcube.cli.__main__:app",
    "redcube.cli.main:app",
    "redcube.cli.main:main",
    "redcube.spec.load:check_spec",
    "redcube:__version__",
    "redcube.agents.a1.control:object_in_gripper",
    "redcube.agents.examples.counter:increment",
    "redcube.nonexistent:f",
    "_private:f",
    "trap:probe",
    "trap:Trap",
    "trap:_hidden",
    "trap:missing",
    "room:Room",
    "room:sense",
    "thermostat_blocks:smooth",
    "thermostat_blocks:smoth",
    "../trap:probe",
    "..trap:probe",
    "trap\x00:probe",
    "trap:probe\x00",
    "/tmp/trap:probe",
    "trap.py:probe",
    "trap",
    ":probe",
    "trap:",
    "a.b.c.d:f",
    ".".join(["a"] * 150) + ":f",
    "x" * 300 + ":f",
    "scenarios:f",
    "scenarios.default:f",
    "dir:f",
    "escape:f",
    "os.path:join",
    "json:loads",
    "conveyor_cell",
    "scripted",
    "Scripted",
    "redcube.plants.scripted:ScriptedPlant",
    "redcube.plants.base:Plant",
    "redcube.plants.registry:SourcePlant",
    "trap:NotAPlant",
]
PATHS = [
    "/etc/passwd",
    "/etc/hosts.yaml",
    "../x.yaml",
    "../../../../etc/passwd.yaml",
    "a\x00b.yaml",
    "x" * 300 + ".yaml",
    "x" * 5000 + ".yaml",
    "dir.yaml",
    "escape.yaml",
    "loop.yaml",
    "fifo.yaml",
    "scenarios",
    "scenarios/",
    ".",
    "",
    "~/.bashrc.yaml",
    "scenarios/../scenarios/default.yaml",
    "scenarios/traffic_light.yaml",
    "scenarios/all_kinds.yaml",
    "scenarios/default.yaml",
    "/proc/self/environ",
    "/dev/zero.yaml",
    "C:\\x.yaml",
    "file:///etc/passwd.yaml",
    "scenarios/default.yaml\n",
    " scenarios/default.yaml",
    "scénario.yaml",
    "trap.py",
    "agent_a1.yaml",
    "/" + "a/" * 100 + "x.yaml",
]
CSV_PATHS = [
    "/etc/passwd",
    "../../../etc/passwd",
    "../trap.py",
    "levels.csv\x00",
    "x" * 300,
    "x" * 300 + ".csv",
    "../",
    ".",
    "",
    "dir.csv",
    "fifo.csv",
    "loop.csv",
    "escape.csv",
    "binary.csv",
    "levels.csv/",
    "/dev/zero",
    "/proc/self/environ",
    "levels.csv",
    "../scenarios/levels.csv",
    "~/levels.csv",
]


# -- the YAML tree ---------------------------------------------------------------------------

PathT = tuple[Any, ...]


def paths(node: Any, prefix: PathT = ()) -> list[PathT]:
    """Every place in a tree (the root excluded), parents before children."""
    out: list[PathT] = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append(prefix + (k,))
            out += paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append(prefix + (i,))
            out += paths(v, prefix + (i,))
    return out


def get(node: Any, path: PathT) -> Any:
    for p in path:
        node = node[p]
    return node


def put(node: Any, path: PathT, value: Any) -> None:
    get(node, path[:-1])[path[-1]] = value


def remove(node: Any, path: PathT) -> None:
    parent = get(node, path[:-1])
    del parent[path[-1]]


def rename(node: Any, path: PathT, new: Any) -> None:
    """Rename the key at `path`, keeping its place among its siblings."""
    parent = get(node, path[:-1])
    items = [(new if k == path[-1] else k, v) for k, v in parent.items()]
    parent.clear()
    parent.update(items)


def _last(path: PathT) -> Any:
    return path[-1] if path else None


def where(tree: Any, test: Callable[[PathT], bool]) -> list[PathT]:
    return [p for p in paths(tree) if test(p)]


def _key_paths(tree: Any) -> list[PathT]:
    return [p for p in paths(tree) if isinstance(_last(p), str)]


def op_delete(ch: Chooser, tree: Any) -> str | None:
    found = paths(tree)
    if not found:
        return None
    path = pick(ch, found)
    remove(tree, path)
    return f"delete {path}"


def op_rename(ch: Chooser, tree: Any) -> str | None:
    found = _key_paths(tree)
    if not found:
        return None
    path = pick(ch, found)
    how = ch.below(4)
    if how == 0:
        new: Any = near_miss(ch, path[-1])
    elif how == 1:
        new = pick(ch, KEY_JUNK)
    elif how == 2:
        new = pick(ch, RESERVED)
    else:
        new = pick(ch, [0, 1, -1, True, None, 1.5, 10**50])  # a key that is not text
    if new in get(tree, path[:-1]):
        return None
    rename(tree, path, new)
    return f"rename {path} -> {new!r}"[:300]


def op_retype(ch: Chooser, tree: Any) -> str | None:
    found = paths(tree)
    if not found:
        return None
    path = pick(ch, found)
    value = junk(ch)
    put(tree, path, value)
    return f"retype {path} = {value!r}"[:300]


def op_number(ch: Chooser, tree: Any) -> str | None:
    """A number replaced by an edge case of numbers (or a number-looking text)."""
    found = where(
        tree,
        lambda p: isinstance(get(tree, p), (int, float)) and not isinstance(get(tree, p), bool),
    )
    if not found:
        return None
    path = pick(ch, found)
    how = ch.below(3)
    value: Any = (
        pick(ch, INT_EDGES)
        if how == 0
        else pick(ch, FLOAT_EDGES)
        if how == 1
        else Raw(pick(ch, RAW_NUMBERS))
    )
    put(tree, path, value)
    return f"number {path} = {value!r}"[:300]


ENLARGE_KEYS = {
    "size": [4096, 4097, 10**6, 10**12, 0, -1],
    "period_ms": [1, 3_600_000, 3_600_001, 7, 999_983, 10**9],
    "every_s": [0.001, 0.0001, 1e6, 1e-9],
    "period_s": [1e6, 1e-6, 0.1, 3600],
    "width_s": [1e6, 1e-6],
    "duration_s": [1e6, 3600, 1e-9, 1e300],
    "t": [1e6, 1e7, 1e-9, 0],
    "every_ms": [1],
}


def op_enlarge(ch: Chooser, tree: Any) -> str | None:
    """Sizes, shapes, periods and lists made (much) larger."""
    how = ch.below(5)
    if how == 0:
        found = where(tree, lambda p: _last(p) in ENLARGE_KEYS)
        if not found:
            return None
        path = pick(ch, found)
        value: Any = pick(ch, ENLARGE_KEYS[path[-1]])
        put(tree, path, value)
        return f"enlarge {path} = {value!r}"
    if how == 1:
        found = where(tree, lambda p: _last(p) in ("type",) and get(tree, p) in ("vector", "image"))
        if not found:
            return None
        path = pick(ch, found)
        owner = get(tree, path[:-1])
        if owner["type"] == "vector":
            owner["size"] = pick(ch, [4096, 4097, 100_000, 10**12])
        else:
            side = pick(ch, [8192, 8193, 100_000])
            owner["shape"] = pick(ch, [[side, side, 3], [side, 1, 3], [1, 1, 3], [4, 4, 4], [4, 4]])
        return f"enlarge {path[:-1]} to {owner.get('size', owner.get('shape'))}"
    if how == 2:
        found = where(tree, lambda p: _last(p) == "values" and isinstance(get(tree, p), list))
        if not found:
            return None
        path = pick(ch, found)
        n = pick(ch, [256, 257, 1000])
        put(tree, path, [f"V{i}" for i in range(n)])
        return f"enlarge {path} to {n} values"
    if how == 3:
        found = where(tree, lambda p: isinstance(get(tree, p), list) and get(tree, p))
        if not found:
            return None
        path = pick(ch, found)
        times = pick(ch, [2, 10, 100, 1000])
        items = get(tree, path)
        put(tree, path, [copy.deepcopy(x) for _ in range(times) for x in items][:5000])
        return f"repeat {path} x{times}"
    found = where(tree, lambda p: isinstance(get(tree, p), str))
    if not found:
        return None
    path = pick(ch, found)
    times = pick(ch, [10, 100, 1000])
    put(tree, path, get(tree, path) * times)
    return f"lengthen {path} x{times}"


def op_duplicate(ch: Chooser, tree: Any) -> str | None:
    """A subtree copied under a new name (or appended once more to its list)."""
    found = [p for p in paths(tree) if isinstance(get(tree, p), (dict, list))]
    if not found:
        return None
    path = pick(ch, found)
    parent = get(tree, path[:-1])
    value = copy.deepcopy(get(tree, path))
    if isinstance(parent, list):
        parent.append(value)
        return f"duplicate {path} at the end of its list"
    count = pick(ch, [1, 1, 1, 20, 200])
    for i in range(count):
        name = (
            f"{path[-1]}_{i + 2}"
            if count > 1 or chance(ch, 70)
            else pick(ch, [*RESERVED, *KEY_JUNK])
        )
        if name not in parent:
            parent[name] = copy.deepcopy(value)
    return f"duplicate {path} x{count}"


def op_move(ch: Chooser, tree: Any) -> str | None:
    """One part of the tree put in the place of another (a behaviour where a field goes)."""
    found = paths(tree)
    if len(found) < 2:
        return None
    a, b = pick(ch, found), pick(ch, found)
    if a[: len(b)] == b or b[: len(a)] == a:
        return None
    put(tree, a, copy.deepcopy(get(tree, b)))
    return f"move {b} to {a}"


def op_condition(ch: Chooser, tree: Any) -> str | None:
    found = where(tree, lambda p: _last(p) in ("initial", "terminal", "when"))
    found += where(
        tree,
        lambda p: len(p) > 1 and p[-2] in ("set", "in", "out") and isinstance(get(tree, p), str),
    )
    if not found:
        return None
    path = pick(ch, found)
    injection = pick(ch, CONDITION_INJECTIONS)
    old = get(tree, path)
    how = ch.below(4)
    if how == 0 or not isinstance(old, str):
        new = injection
    elif how == 1:
        new = f"{old} and {injection}"
    elif how == 2:
        new = f"not ({old}) or ({injection})"
    else:
        new = f"{injection} {pick(ch, ['and', 'or', '==', '<', '+', '.', ','])} {old}"
    put(tree, path, new)
    return f"condition {path} = {new[:80]!r}"


def _plant(tree: Any) -> dict[str, Any] | None:
    if not isinstance(tree, dict):
        return None
    plant = tree.get("plant")
    if not isinstance(plant, dict):
        plant = {"model": "scripted"}
        tree["plant"] = plant
    return plant


def op_binding(ch: Chooser, tree: Any) -> str | None:
    found = where(tree, lambda p: _last(p) == "call" or p == ("plant", "model"))
    target = pick(ch, BINDINGS)
    if not found or chance(ch, 20):
        plant = _plant(tree)
        if plant is None:
            return None
        plant["model"] = target
        return f"plant.model = {target[:80]!r}"
    path = pick(ch, found)
    put(tree, path, target)
    return f"binding {path} = {target[:80]!r}"


def op_path(ch: Chooser, tree: Any) -> str | None:
    """`plant.scenario` (a spec) or a CSV `file` (a scenario) pointed at an odd place."""
    csv = where(tree, lambda p: _last(p) == "file" and len(p) > 1 and p[-2] == "csv")
    if csv:
        path = pick(ch, csv)
        value = pick(ch, CSV_PATHS)
        put(tree, path, value)
        return f"csv file {path} = {value[:80]!r}"
    if isinstance(tree, dict) and "devices" in tree and "agents" not in tree:
        devices = tree["devices"]
        if isinstance(devices, dict) and devices:
            name = pick(ch, sorted(map(str, devices)))
            chans = devices[name]
            if isinstance(chans, dict) and chans:
                channel = pick(ch, sorted(map(str, chans)))
                value = pick(ch, CSV_PATHS)
                chans[channel] = {"csv": {"file": value}}
                return f"csv file of {name}.{channel} = {value[:80]!r}"
        return None
    plant = _plant(tree)
    if plant is None:
        return None
    value = pick(ch, PATHS)
    plant["scenario"] = value
    if chance(ch, 30):
        plant["model"] = pick(ch, ["scripted", "conveyor_cell"])
    return f"plant.scenario = {value[:80]!r} (model {plant.get('model')!r})"


def op_swap_name(ch: Chooser, tree: Any) -> str | None:
    """A text replaced by another text of the same file: names point elsewhere, and the
    spec often stays well formed, so the checks past the first round are reached."""
    found = where(tree, lambda p: isinstance(get(tree, p), str) and len(get(tree, p)) < 80)
    if len(found) < 2:
        return None
    path, other = pick(ch, found), pick(ch, found)
    value = get(tree, other)
    put(tree, path, value)
    return f"swap {path} = {value!r} (from {other})"


KINDS = list(FIELD_KINDS)  # the value types a field may declare: the registry's


def op_field_kind(ch: Chooser, tree: Any) -> str | None:
    """A field of another kind, with what that kind needs (size, values, shape)."""
    found = where(tree, lambda p: _last(p) == "type" and get(tree, p) in KINDS)
    if not found:
        return None
    path = pick(ch, found)
    field_ = get(tree, path[:-1])
    kind = pick(ch, KINDS)
    for key in ("size", "values", "shape", "init"):
        if chance(ch, 70):
            field_.pop(key, None)
    field_["type"] = kind
    if kind == "vector" and "size" not in field_:
        field_["size"] = pick(ch, [1, 3, 6])
    if kind == "enum" and "values" not in field_:
        field_["values"] = pick(ch, [["A", "B"], ["ON"], ["COOL", "HOT"]])
    if kind == "image" and chance(ch, 50):
        field_["shape"] = [4, 4, 3]
    return f"kind {path[:-1]} = {kind}"


def op_condition_mix(ch: Chooser, tree: Any) -> str | None:
    """A condition made of the file's own conditions: negated, joined, swapped, true or
    false; the spec stays well formed and the proofs get new questions."""
    found = where(tree, lambda p: _last(p) in ("initial", "terminal", "when"))
    if not found:
        return None
    path, other = pick(ch, found), pick(ch, found)
    a, b = get(tree, path), get(tree, other)
    text = lambda v: ("true" if v else "false") if isinstance(v, bool) else str(v)  # noqa: E731
    how = ch.below(6)
    new: Any = (
        f"not ({text(a)})"
        if how == 0
        else f"({text(a)}) or ({text(b)})"
        if how == 1
        else f"({text(a)}) and ({text(b)})"
        if how == 2
        else b
        if how == 3
        else (not a if isinstance(a, bool) else bool(ch.below(2)))
        if how == 4
        else f"({text(a)}) == ({text(b)})"
    )
    put(tree, path, new)
    return f"condition {path} = {str(new)[:80]!r}"


def op_small_number(ch: Chooser, tree: Any) -> str | None:
    """A number changed to another ordinary one (periods, sizes, values): still well formed."""
    found = where(
        tree,
        lambda p: isinstance(get(tree, p), (int, float)) and not isinstance(get(tree, p), bool),
    )
    if not found:
        return None
    path = pick(ch, found)
    old = get(tree, path)
    if isinstance(old, int):
        value: Any = pick(ch, [1, 2, 3, 5, 7, 10, 20, 25, 33, 40, 50, 100, 1000, old * 2, old + 1])
    else:
        value = pick(ch, [0.0, 0.5, 1.0, -1.0, 1e-6, 123.456, old * 10, -old])
    put(tree, path, value)
    return f"small number {path} = {value!r}"


NEW_NAMES = [
    "c" + "x" * 299,
    "y" * 120,
    "memory",
    "steps",
    "t",
    "new",
    "not",
    "and",
    "or",
    "true",
    "false",
    "identity",
    "value",
    "lambda",
    "class",
    "None",
    "True",
    "import",
    "__import__",
    "__class__",
    "_",
    "os",
    "sys",
    "ñame",
    "名前",
    "a-b",
    "1x",
    "x.y",
]


USER_NAMED = {
    "agents",
    "subsystems",
    "memory",
    "inputs",
    "outputs",
    "behaviours",
    "devices",
    "fields",
    "assumptions",
}
"""The mappings whose keys are names the spec's author chose."""


def _renamed(value: Any, old: str, new: str) -> Any:
    """`value` with the name `old` replaced by `new` everywhere: keys, texts, and names in
    texts (conditions, `from`/`to`, BUFFER.FIELD)."""
    word = re.compile(rf"(?<![A-Za-z0-9_]){re.escape(old)}(?![A-Za-z0-9_])")
    if isinstance(value, dict):
        return {(new if k == old else k): _renamed(v, old, new) for k, v in value.items()}
    if isinstance(value, list):
        return [_renamed(v, old, new) for v in value]
    if isinstance(value, str):
        return word.sub(lambda _m: new, value)
    return value


def op_rename_everywhere(ch: Chooser, tree: Any) -> str | None:
    """A name (a subsystem, buffer, field, behaviour, device...) renamed consistently in the
    whole file: to a very long name, a word of the condition language, a Python keyword or
    builtin, or what is not a name; a spec that was valid often stays so."""
    names = sorted(
        {
            str(p[-1])
            for p in _key_paths(tree)
            if len(p) > 1 and p[-2] in USER_NAMED and re.fullmatch(r"[A-Za-z_]\w*", str(p[-1]))
        }
    )
    if not names or not isinstance(tree, dict):
        return None
    old, new = pick(ch, names), pick(ch, NEW_NAMES)
    renamed = _renamed(tree, old, new)
    tree.clear()
    tree.update(renamed)
    return f"rename {old!r} everywhere to {new[:40]!r}"


# -- aimed at systems of several agents, templates, faults, several arms -------------------


def _agents(tree: Any) -> dict[str, Any]:
    agents = tree.get("agents") if isinstance(tree, dict) else None
    return agents if isinstance(agents, dict) else {}


def _names_in(tree: Any) -> tuple[list[str], dict[str, list[str]], list[str]]:
    """The agents, each agent's subsystem and buffer names (SUB.BUF), and the devices."""
    agents = _agents(tree)
    buffers: dict[str, list[str]] = {}
    for agent, body in agents.items():
        subs = body.get("subsystems") if isinstance(body, dict) else None
        found = []
        for sub, sbody in subs.items() if isinstance(subs, dict) else ():
            for side in ("inputs", "outputs"):
                bufs = sbody.get(side) if isinstance(sbody, dict) else None
                found += [f"{sub}.{b}" for b in (bufs if isinstance(bufs, dict) else ())]
        buffers[str(agent)] = found or ["c.x"]
    devices = tree.get("devices") if isinstance(tree, dict) else None
    return (
        [str(a) for a in agents],
        buffers,
        [str(d) for d in (devices if isinstance(devices, dict) else ())],
    )


def op_peer(ch: Chooser, tree: Any) -> str | None:
    """A buffer's `from` or `to` pointed at another agent's buffer, or at what is no
    AGENT.SUBSYSTEM.BUFFER: an unknown agent, the own agent, four parts, a device, empty
    parts, a placeholder."""
    found = where(tree, lambda p: _last(p) in ("from", "to") and isinstance(get(tree, p), str))
    if not found:
        return None
    path = pick(ch, found)
    old = get(tree, path)
    agents, buffers, devices = _names_in(tree)
    own = str(path[1]) if len(path) > 1 and path[0] == "agents" else "a1"
    other = pick(ch, agents) if agents else "a2"
    device = pick(ch, devices) if devices else "E1"
    how = ch.below(12)
    new = (
        f"{other}.{pick(ch, buffers.get(other, ['c.x']))}"  # another agent's buffer
        if how == 0
        else f"{own}.{pick(ch, buffers.get(own, ['c.x']))}"  # the own agent, qualified
        if how == 1
        else f"{pick(ch, ['a9', 'agents', 'c', 'e', 'memory', 'x' * 300])}.{old}"
        if how == 2
        else f"{other}.{old}.x"  # four parts
        if how == 3
        else f"{other}.{device}"
        if how == 4
        else f"{other}.{device}.x"
        if how == 5
        else device
        if how == 6
        else pick(ch, [f"{other}..x", f".{old}", f"{old}.", "a.b.c.d.e", "...", f"{other}.c"])
        if how == 7
        else pick(ch, ["${peer}.c.x", "${peer}.${peer}.x", "$${peer}.c.x", "${}.c.x"])
        if how == 8
        else ".".join([other] * pick(ch, [3, 4, 50]))
        if how == 9
        else f"{other}.{pick(ch, ['memory', 'steps', 'new', '🙂', ''])}.x"
        if how == 10
        else f"{pick(ch, agents) if agents else own}.{old}"
    )
    put(tree, path, new)
    return f"peer {path} = {new[:80]!r} (was {old[:40]!r})"


def op_device_param(ch: Chooser, tree: Any) -> str | None:
    """A `{device_param: ...}` pointed at another agent's device, an unknown one, a device
    without a parameter, a parameter no device has, odd texts; or one put where a device
    parameter is not read, or into a memory field of a subsystem connected to no device."""
    found = where(tree, lambda p: _last(p) == "device_param")
    agents, _, devices = _names_in(tree)
    device = pick(ch, devices) if devices else "E1"
    if not found or ch.below(4) == 0:
        spots = where(tree, lambda p: _last(p) in ("init", "params", "size", "pose", "model"))
        if not spots:
            return None
        path = pick(ch, spots)
        new_ref = {"device_param": f"{device}.{pick(ch, ['pose', 'robot', 'container.pose'])}"}
        put(tree, path, new_ref)
        return f"device_param put at {path}: {new_ref['device_param']!r}"
    path = pick(ch, found)
    old = get(tree, path)
    text = old if isinstance(old, str) else "x"
    head, _, rest = text.partition(".")
    new = pick(
        ch,
        [
            f"{device}.{rest or head}",  # another (or the own) device, qualified
            f"{device}",  # a device alone
            f"E9.{rest or head}",  # no such device
            f"{device}.{head}x",  # no such parameter
            f"{head}..{rest}",
            f".{text}",
            f"{text}.",
            "",
            ".".join([device] * pick(ch, [2, 3, 40])),
            "${p}.pose",
            "x" * 300,
            f"{pick(ch, agents) if agents else 'a1'}.{device}.{rest or head}",
            pick(ch, [[device, rest], 3, None, {"device_param": text}, True]),
        ],
    )
    put(tree, path, new)
    return f"device_param {path} = {str(new)[:80]!r} (was {str(old)[:40]!r})"


def op_agents(ch: Chooser, tree: Any) -> str | None:
    """An agent duplicated (under a new name, a device's, a subsystem's, many times), its
    `instance_of` pointed at another or an unknown template, or both written at once."""
    agents = _agents(tree)
    if not agents:
        return None
    name = pick(ch, sorted(map(str, agents)))
    body = agents[name]
    how = ch.below(6)
    if how == 0:
        _, _, devices = _names_in(tree)
        new = pick(ch, [f"{name}_2", *devices, "c", "e", "templates", "x" * 300, "a.b"])
        if new in agents:
            return None
        agents[new] = copy.deepcopy(body)
        return f"agent {name} duplicated as {new[:40]!r}"
    if how == 1:
        count = pick(ch, [10, 100, 300])
        for i in range(count):
            agents.setdefault(f"{name}_{i}", copy.deepcopy(body))
        return f"agent {name} duplicated x{count}"
    templates = tree.get("templates") if isinstance(tree, dict) else None
    names = sorted(map(str, templates)) if isinstance(templates, dict) else []
    if not isinstance(body, dict):
        return None
    if how == 2 and len(agents) > 1:  # two agents swap the templates they instantiate
        other = pick(ch, sorted(map(str, agents)))
        o = agents[other]
        if isinstance(o, dict) and "instance_of" in body and "instance_of" in o:
            body["instance_of"], o["instance_of"] = o["instance_of"], body["instance_of"]
            return f"agents {name} and {other} swap instance_of"
    if how in (2, 3):
        new_t: Any = pick(ch, [*names, *names, "missing", "", "agents", None, 1, ["x"]])
        body["instance_of"] = new_t
        return f"agent {name} instance_of = {new_t!r}"
    if how == 4:  # an instance that also writes its subsystems, or a template it is not
        subs = {"c": {"kind": "control", "period_ms": 10, "behaviours": {}}}
        body.setdefault("subsystems", subs)
        body.setdefault("instance_of", pick(ch, names) if names else "t")
        return f"agent {name} both instance and written out"
    # a subsystem made an instance of a template (of the wrong kind, perhaps)
    subs = body.get("subsystems")
    if not isinstance(subs, dict) or not subs:
        return None
    sub = pick(ch, sorted(map(str, subs)))
    subs[sub] = {"instance_of": pick(ch, [*names, "missing"]), "with": {"to": "c.x", "sub": sub}}
    return f"subsystem {name}.{sub} = instance of {subs[sub]['instance_of']!r}"


PLACEHOLDERS = [
    "${unknown}",
    "${}",
    "${ sub }",
    "${sub.x}",
    "${${sub}}",
    "${sub}${sub}",
    "${sub",
    "$${sub}",
    "$$${sub}",
    "$",
    "${" * 500 + "}" * 500,
    "${" + "x" * 5000 + "}",
    "${sub}" * 2000,
    "${peer}",
    "${lamp}",
    "${limit}",
    "${period}",
    "${start}",
    "${to}",
    "x${period}y",
    "${__class__}",
    "${🙂}",
    "${sub}\n${sub}",
]


def op_with(ch: Chooser, tree: Any) -> str | None:
    """An instance's `with` values: one removed, retyped, made huge, an unknown one added,
    one made a placeholder (itself, another, unknown), or `with` not a mapping."""
    found = where(tree, lambda p: _last(p) == "with" and isinstance(get(tree, p), dict))
    if not found:
        return None
    path = pick(ch, found)
    values = get(tree, path)
    keys = sorted(map(str, values))
    key = pick(ch, keys) if keys else "sub"
    how = ch.below(7)
    if how == 0 and keys:
        del values[key]
        return f"with {path}: {key} removed"
    if how == 1:
        values[key] = junk(ch)
        return f"with {path}: {key} = {values[key]!r}"[:300]
    if how == 2:
        old = values.get(key, "c")
        big: Any = (
            str(old) * pick(ch, [100, 10_000])
            if chance(ch, 50)
            else [copy.deepcopy(old) for _ in range(pick(ch, [100, 5000]))]
        )
        values[key] = big
        return f"with {path}: {key} enlarged"
    if how == 3:
        values[pick(ch, ["unknown", "with", "instance_of", "x" * 300, *keys])] = 1
        return f"with {path}: a parameter added"
    if how == 4:
        values[key] = pick(ch, [f"${{{key}}}", *PLACEHOLDERS])
        return f"with {path}: {key} = {str(values[key])[:60]!r}"
    if how == 5:
        for k in keys:
            values[k] = f"${{{pick(ch, keys)}}}"
        return f"with {path}: every value a placeholder"
    put(tree, path, junk(ch))
    return f"with {path} = {get(tree, path)!r}"[:300]


def op_placeholder(ch: Chooser, tree: Any) -> str | None:
    """`${...}` put into a template's body (as a value, inside a text, as a key) or a
    parameter's default: unknown, nested, recursive, huge, escaped, unterminated."""
    if not isinstance(tree, dict) or not isinstance(tree.get("templates"), dict):
        return None
    found = [("templates", *p) for p in paths(tree["templates"])]
    if not found:
        return None
    path = pick(ch, found)
    text = pick(ch, PLACEHOLDERS)
    how = ch.below(4)
    value = get(tree, path)
    if how == 0 or not isinstance(value, (str, dict)):
        put(tree, path, text)
        return f"placeholder {path} = {text[:60]!r}"
    if how == 1 and isinstance(value, str):
        put(tree, path, value + text)
        return f"placeholder {path} += {text[:60]!r}"
    if isinstance(value, dict) and value:
        key = pick(ch, sorted(map(str, value)))
        if how == 2:
            rename(tree, (*path, key), text)
            return f"placeholder key {path}.{key} -> {text[:60]!r}"
        value[key] = text
        return f"placeholder {path}.{key} = {text[:60]!r}"
    # a parameter whose default is a placeholder (of itself, of another)
    params = where(tree, lambda p: len(p) > 3 and p[0] == "templates" and p[-2] == "params")
    if not params:
        return None
    param = pick(ch, params)
    other = pick(ch, params)[-1]
    if isinstance(get(tree, param), dict):
        get(tree, param)["default"] = f"${{{other}}}"
        return f"default of {param} = ${{{other}}}"
    return None


def op_template_cycle(ch: Chooser, tree: Any) -> str | None:
    """Templates that instantiate each other (or themselves), a chain deeper than allowed,
    or an instance as a whole template body."""
    if not isinstance(tree, dict):
        return None
    templates = tree.get("templates")
    if not isinstance(templates, dict) or not templates:
        return None
    names = sorted(map(str, templates))
    a, b = pick(ch, names), pick(ch, names)
    how = ch.below(4)
    ta = templates[a]
    if not isinstance(ta, dict):
        return None
    if how == 0 and isinstance(ta.get("agent"), dict):
        subs = ta["agent"].setdefault("subsystems", {})
        if isinstance(subs, dict):
            subs["loop"] = {"instance_of": b, "with": {"sub": "loop", "to": "c.x"}}
            return f"template {a} has a subsystem instance of {b}"
    if how == 1:
        body_key = "agent" if "agent" in ta else "subsystem"
        ta[body_key] = {"instance_of": b}
        return f"template {a}'s {body_key} is an instance of {b}"
    if how == 2:  # a chain of templates, each an instance of the next
        depth = pick(ch, [7, 8, 9, 20, 100])
        base = copy.deepcopy(ta)
        for i in range(depth):
            templates[f"chain{i}"] = {
                "agent": {"subsystems": {f"s{i}": {"instance_of": f"chain{i + 1}"}}}
            }
        templates[f"chain{depth}"] = base
        _agents(tree).setdefault("chained", {"instance_of": "chain0"})
        return f"templates chained {depth} deep"
    # every template an instance of the next one, in a ring
    for x, y in zip(names, names[1:] + names[:1], strict=True):
        t = templates[x]
        if isinstance(t, dict):
            key = "agent" if "agent" in t or "subsystem" not in t else "subsystem"
            t[key] = {"instance_of": y, "with": {}}
    return f"templates {names} instantiate each other in a ring"


TEMPLATE_FILES = [
    "lib/counters.yaml",
    "lib/../lib/counters.yaml",
    "./lib/counters.yaml",
    "lib",
    "lib/",
    "../x.yaml",
    "../../../../etc/passwd.yaml",
    "/etc/passwd",
    "/etc/hosts.yaml",
    "SELF",
    "agent_a1.yaml",
    "token_ring.yaml",
    "instances.yaml",
    "scenarios/default.yaml",
    "scenarios/levels.csv",
    "trap.py",
    "dir.yaml",
    "fifo.yaml",
    "escape.yaml",
    "loop.yaml",
    "missing.yaml",
    "",
    "a\x00b.yaml",
    "x" * 300 + ".yaml",
    "lib/counters.yaml\n",
    "LIB/counters.yaml",
    "/proc/self/environ",
    "/dev/zero.yaml",
]


def op_template_file(ch: Chooser, tree: Any) -> str | None:
    """A template taken from a file: outside the folder, the spec itself, a scenario, code,
    a directory, a FIFO, a symlink out, nothing; with an instance of it."""
    if not isinstance(tree, dict) or "agents" not in tree:
        return None
    templates = tree.get("templates")
    if not isinstance(templates, dict):
        templates = {}
        tree["templates"] = templates
    file: Any = pick(ch, TEMPLATE_FILES)
    if file == "SELF":
        file = pick(ch, sorted(SPEC_SEEDS))  # the spec itself, when it is this one
    if chance(ch, 10):
        file = pick(ch, [1, None, ["lib/counters.yaml"], {"file": "lib/counters.yaml"}])
    entry: dict[str, Any] = {"file": file}
    if chance(ch, 80):
        entry["template"] = pick(ch, ["counter", "counter", "idle", "relay", "missing", "", 1])
    if chance(ch, 15):
        entry[pick(ch, ["params", "agent", "meaning", "with"])] = {}
    name = pick(ch, ["counter", "lib", "t", *sorted(map(str, templates))])
    templates[name] = entry
    agents = tree["agents"]
    if isinstance(agents, dict):
        agents[pick(ch, ["zz", *sorted(map(str, agents))])] = {
            "instance_of": name,
            "with": {"sub": pick(ch, ["c", "c2", "e"])},
        }
    return f"template {name} from file {str(file)[:80]!r}"


FAULT_VALUES: list[Any] = [
    "nan",
    "NaN",
    ".nan",
    "inf",
    Raw(".nan"),
    Raw(".inf"),
    Raw("-.inf"),
    Raw("1e999"),
    1e308,
    -1e308,
    5e-324,
    -1,
    0,
    -0.0,
    10**19,
    [1e308, 1e308],
    [-1, 5],
    [5, 1],
    [math.nan, 1],
    [1, 2, 3],
    [],
    [[1, 2]],
    {"min": 1, "max": 2},
    "1.5 s",
    "1.5",
    True,
    None,
]
FAULT_FIELDS = ["rate_per_min", "duration_s", "after_s", "distance_m", "speed_change_mps", "at"]


def op_fault(ch: Chooser, tree: Any) -> str | None:
    """A scenario's faults made absurd: rates, durations, sizes and times as NaN-like texts,
    1e308, negative, reversed, huge lists of times; unknown kinds; `at` with a rate."""
    if not isinstance(tree, dict):
        return None
    faults = tree.get("faults")
    if not isinstance(faults, dict):
        if "cubes" not in tree and "belt" not in tree:
            return None
        faults = {"camera_blackout": {"rate_per_min": 1}}
        tree["faults"] = faults
    kinds = sorted(map(str, faults))
    how = ch.below(6)
    if how == 0 or not kinds:
        kind = pick(ch, ["camera_dropout", "blackout", "belt_stop", "x" * 300, "", "at"])
        faults[kind] = pick(ch, [{"rate_per_min": 1}, {}, None, [], 1])
        return f"fault {kind[:40]!r} added"
    kind = pick(ch, kinds)
    entry = faults[kind]
    if not isinstance(entry, dict):
        entry = {}
        faults[kind] = entry
    if how == 1:  # times: many, unordered, past the run, texts
        count = pick(ch, [0, 1, 100, 1000, 5000])
        entry.pop("rate_per_min", None) if chance(ch, 70) else None
        entry["at"] = pick(
            ch,
            [
                [i * 0.01 for i in range(count)],
                [30.0] * count,
                list(range(count, 0, -1)),
                [1e308, -1, 3599.9, 3600.1],
                ["5", "nan", None],
            ],
        )
        return f"fault {kind} at: {len(entry['at'])} times"
    if how == 2:  # both ways of timing, or neither
        if chance(ch, 50):
            entry["at"], entry["rate_per_min"] = [1.0], 1
        else:
            entry.pop("at", None)
            entry.pop("rate_per_min", None)
        return f"fault {kind}: at and rate_per_min {'both' if 'at' in entry else 'neither'}"
    fname = pick(ch, FAULT_FIELDS)
    value = pick(ch, FAULT_VALUES)
    if how == 3 and fname == "at":
        value = [value]
    entry[fname] = copy.deepcopy(value)
    if how == 4 and chance(ch, 50):  # the whole run shortened under the faults
        tree["duration_s"] = pick(ch, [0.001, 0.5, 1, 3600, 3600.1])
    return f"fault {kind}.{fname} = {value!r}"[:300]


ARM_VALUES: list[Any] = [
    {},
    {"base": {"xyz": [0.0, 0.0, 0.0]}},
    {"base": {"xyz": [0.1, 0.0, 0.0]}},
    {"base": {"xyz": [0.4, 0.0, 0.0]}},
    {"base": {"xyz": [1e308, 0.0, 0.0]}},
    {"base": {"xyz": [Raw(".nan"), 0.0, 0.0]}},
    {"base": {"xyz": [0.9, 0.0]}},
    {"base": {"xyz": "here"}},
    {"base": {"xyz": [0.9, 0.0, 0.0], "rpy": [0, 0, 1e308]}},
    {"base": {"xyz": [0.9, 0.0, 0.0], "quat": [0, 0, 0, 0]}},
    {"container": {"pose": {"xyz": [0.0, 0.0, 0.0]}}},
    {"container": {"pose": {"xyz": [1e6, 1e6, 0.0]}}},
    {"container": None},
    {"base": None, "container": {}},
    {"bsae": {"xyz": [0.9, 0.0, 0.0]}},
    None,
    [],
    1,
]
CAMERA_VALUES: list[Any] = [
    {},
    {"width": 10**6, "height": 10**6},
    {"width": 1, "height": 1},
    {"width": 0},
    {"fov_deg": 0},
    {"fov_deg": 180},
    {"fov_deg": Raw(".nan")},
    {"pose": {"xyz": [0.0, 0.0, 0.0]}},
    {"pose": {"xyz": [1e308, 0, 0], "rpy": [0, 0, 0]}},
    {"pose": None},
    None,
    "R1",
]


def op_arms(ch: Chooser, tree: Any) -> str | None:
    """A conveyor cell's arms and cameras: too close, at one place, too many, absurd poses,
    misnamed (an arm named like a camera, a device the spec does not declare)."""
    plant = tree.get("plant") if isinstance(tree, dict) else None
    if not isinstance(plant, dict) or plant.get("model") != "conveyor_cell":
        return None
    params = plant.get("params")
    if not isinstance(params, dict):
        params = {}
        plant["params"] = params
    which = "arms" if chance(ch, 60) else "cameras"
    group = params.get(which)
    if not isinstance(group, dict):
        group = {"E1": {}} if which == "arms" else {"R1": {}}
        params[which] = group
    values = ARM_VALUES if which == "arms" else CAMERA_VALUES
    how = ch.below(4)
    if how == 0:  # many of them, in a row or at one place
        count = pick(ch, [3, 10, 50, 500])
        step = pick(ch, [0.0, 0.45, 0.9])
        prefix = "E" if which == "arms" else "R"
        for i in range(count):
            value = (
                {"base": {"xyz": [i * step, 0.0, 0.0]}}
                if which == "arms"
                else {"pose": {"xyz": [i * step, 0.4, 0.55]}}
            )
            group.setdefault(f"{prefix}{i + 1}", value)
        return f"{which}: {count} of them, {step} m apart"
    if how == 1:
        name = pick(ch, ["E2", "E3", "R1", "R2", "E", "e1", "x" * 300, "a1", "E1.x", "", "c"])
        group[name] = copy.deepcopy(pick(ch, values))
        return f"{which}.{name[:40]} = {group[name]!r}"[:300]
    names = sorted(map(str, group))
    if not names:
        return None
    name = pick(ch, names)
    if how == 2:
        group[name] = copy.deepcopy(pick(ch, values))
        return f"{which}.{name} = {group[name]!r}"[:300]
    params[which] = pick(ch, [[], None, "E1", {}, [{"E1": {}}], 1])
    return f"{which} = {params[which]!r}"


OpT = tuple[str, Callable[[Chooser, Any], str | None], int]

FEATURE_OPS: list[OpT] = [
    ("peer", op_peer, 10),
    ("agents", op_agents, 8),
    ("with", op_with, 10),
    ("placeholder", op_placeholder, 10),
    ("cycle", op_template_cycle, 5),
    ("file", op_template_file, 6),
    ("fault", op_fault, 12),
    ("arms", op_arms, 8),
    ("device_param", op_device_param, 8),
]
"""The ops aimed at inter-agent buffers, templates and instances, faults, several arms,
device parameters read by the design."""

TREE_OPS: list[OpT] = [
    ("delete", op_delete, 10),
    ("rename", op_rename, 10),
    ("retype", op_retype, 16),
    ("number", op_number, 10),
    ("enlarge", op_enlarge, 8),
    ("duplicate", op_duplicate, 10),
    ("move", op_move, 5),
    ("condition", op_condition, 14),
    ("binding", op_binding, 9),
    ("path", op_path, 8),
    ("swap", op_swap_name, 10),
    ("kind", op_field_kind, 6),
    ("mix", op_condition_mix, 12),
    ("small", op_small_number, 10),
    ("everywhere", op_rename_everywhere, 10),
    *FEATURE_OPS,
]
"""Each op with its weight. A mutant's first op is one of FEATURE_OPS 40% of the time; an
op that finds nothing to do in a file (a fault in a spec, a peer in a scenario) gives way
to another."""


def _weighted(ch: Chooser, ops: Sequence[tuple[str, Any, int]]) -> tuple[str, Any, int]:
    total = sum(w for _, _, w in ops)
    n = ch.below(total)
    for op in ops:
        n -= op[2]
        if n < 0:
            return op
    return ops[-1]


# -- back to text -------------------------------------------------------------------------


class _Dumper(yaml.SafeDumper):
    pass


def _represent_raw(dumper: yaml.SafeDumper, raw: Raw) -> yaml.Node:
    return dumper.represent_scalar(
        "tag:yaml.org,2002:str", _RAW_TOKENS.setdefault(raw.text, f"RAWTOKEN{len(_RAW_TOKENS)}Z")
    )


_RAW_TOKENS: dict[str, str] = {}
_Dumper.add_representer(Raw, _represent_raw)


def dump(ch: Chooser, tree: Any) -> str:
    """The tree as YAML text, in one of several styles; `Raw` values written as they are."""
    style = ch.below(6)
    options: dict[str, Any] = {"sort_keys": False, "allow_unicode": chance(ch, 70)}
    if style == 1:
        options["default_flow_style"] = None
    elif style == 2:
        options["default_flow_style"] = True
        options["width"] = pick(ch, [20, 80, 10**6])
    elif style == 3:
        options["indent"] = pick(ch, [3, 4, 8])
    elif style == 4:
        options["canonical"] = True
    elif style == 5:
        options["explicit_start"] = True
        options["explicit_end"] = chance(ch, 50)
    else:
        options["default_flow_style"] = False
    text = yaml.dump(tree, Dumper=_Dumper, **options)
    for raw, token in _RAW_TOKENS.items():
        if token in text:
            text = re.sub(rf"(?:!!str )?['\"]?{token}['\"]?", lambda _m, r=raw: r, text)
    return text


# -- the text -------------------------------------------------------------------------------

SNIPPETS = [
    b"&a ",
    b"*a",
    b"*undefined ",
    b"&a [*a]",
    b"!!python/object/apply:os.system ['touch PWNED_TEXT'] ",
    b"!!python/object/new:os.system ['touch PWNED_TEXT'] ",
    b"!!python/name:os.system ",
    b"!!binary ",
    b"!!set ",
    b"!custom ",
    b"!<tag:yaml.org,2002:python/none> ",
    b"<<: {a: 1}\n",
    b"<<: *a\n",
    b"\t",
    b"\xef\xbb\xbf",
    b"\r\n",
    b"\r",
    b"\xc2\x85",
    b"\xe2\x80\xa8",
    b"\x00",
    b"\xff\xfe",
    b"\xed\xa0\x80",
    b"\xc3",
    b"\x1b[2J",
    b"---\n",
    b"...\n",
    b"%YAML 1.1\n---\n",
    b"%TAG ! tag:example.com,2000:\n---\n",
    b"? [a, b]\n: c\n",
    b"? ",
    b"{",
    b"}",
    b"[",
    b"]",
    b"|\n",
    b">-\n",
    b'"unterminated',
    b"'",
    b": ",
    b"- ",
    b"#",
    b",",
    b"[" * 120 + b"]" * 120,
    b"{a: " * 120 + b"1" + b"}" * 120,
    b"x" * 100_000,
    b"9" * 5000,
    b"a: &b [&c [*b]]\n",
    b"lol: &l1 [a, a, a, a, a, a, a, a, a]\nlol2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]\n"
    b"lol3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]\nlol4: [*l3, *l3, *l3, *l3, *l3, *l3]\n",
]


def _line_starts(data: bytes) -> list[int]:
    return [0] + [m.end() for m in re.finditer(rb"\n", data)]


def text_op(ch: Chooser, data: bytes) -> tuple[bytes, str]:
    """One damage to the file's bytes, and what it was."""
    how = ch.below(10)
    n = len(data)
    if how == 0 and n:
        out = bytearray(data)
        count = pick(ch, [1, 1, 2, 5, 20])
        for _ in range(count):
            i = ch.below(n)
            out[i] = (
                ch.below(256) if chance(ch, 50) else pick(ch, list(b":-[]{}&*!|>'\"#%@`\t\n ,?"))
            )
        return bytes(out), f"flip {count} bytes"
    if how == 1:
        cut = ch.below(n + 1)
        return data[:cut], f"truncate at {cut}"
    if how in (2, 3):
        snippet = pick(ch, SNIPPETS)
        starts = _line_starts(data)
        i = pick(ch, starts) if chance(ch, 50) else ch.below(n + 1)
        if how == 3 and n:  # after a key's colon, where a value starts
            colons = [m.end() for m in re.finditer(rb": ", data)]
            if colons:
                i = pick(ch, colons)
        return data[:i] + snippet + data[i:], f"insert {snippet[:30]!r} at {i}"
    lines = data.split(b"\n")
    if how == 4:
        i = ch.below(len(lines))
        what = ch.below(3)
        if what == 0:
            del lines[i]
            return b"\n".join(lines), f"delete line {i + 1}"
        if what == 1:
            lines.insert(i, lines[ch.below(len(lines))])
            return b"\n".join(lines), f"duplicate a line at {i + 1}"
        j = ch.below(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines), f"swap lines {i + 1} and {j + 1}"
    if how == 5:
        i = ch.below(len(lines))
        what = ch.below(3)
        if what == 0:
            lines[i] = b" " * pick(ch, [1, 2, 3]) + lines[i]
        elif what == 1:
            lines[i] = lines[i].lstrip(b" ")
        else:
            stripped = lines[i].lstrip(b" ")
            lines[i] = b"\t" * ((len(lines[i]) - len(stripped)) // 2 or 1) + stripped
        return b"\n".join(lines), f"re-indent line {i + 1}"
    if how == 6:
        what = ch.below(5)
        if what == 0:
            return data.replace(b"\n", b"\r\n"), "CRLF line ends"
        if what == 1:
            return data.replace(b"\n", b"\r"), "CR line ends"
        if what == 2:
            return data.replace(b"\n", b"\xc2\x85"), "NEL line ends"
        if what == 3:
            return data.replace(b"\n", b"\xe2\x80\xa8"), "U+2028 line ends"
        return data.replace(b"\n", b"\r\n", data.count(b"\n") // 2), "CRLF in half the lines"
    if how == 7:
        what = ch.below(4)
        if what == 0:
            return b"\xef\xbb\xbf" + data, "BOM"
        if what == 1:
            return b"\xef\xbb\xbf\xef\xbb\xbf" + data, "two BOMs"
        text = data.decode("utf-8", errors="replace")
        if what == 2:
            return text.encode("utf-16"), "UTF-16 with BOM"
        return text.encode("latin-1", errors="replace"), "latin-1"
    if how == 8:  # an anchor on one value, aliases to it elsewhere
        colons = [m.end() for m in re.finditer(rb": ", data)]
        if len(colons) < 2:
            return data + b"\n*a", "alias at the end"
        i, j = sorted((pick(ch, colons), pick(ch, colons)))
        if i == j:
            return data[:i] + b"&a *a" + data[i:], "alias to itself"
        name = pick(ch, [b"a", b"x" * 300, b"\xc3\xb1"])
        rest = data[j:]
        end = rest.find(b"\n")
        rest = rest[end:] if end >= 0 else b""
        return data[:i] + b"&" + name + b" " + data[i:j] + b"*" + name + rest, "anchor and alias"
    # the tail of the file repeated: more of everything
    times = pick(ch, [2, 10, 50])
    cut = ch.below(n + 1)
    return data[:cut] + data[cut:] * times, f"repeat the tail from {cut} x{times}"


# -- whole mutants --------------------------------------------------------------------------


def _load(path: Path) -> Any:
    from redcube.spec.source import parse_yaml

    return parse_yaml(path.read_text(encoding="utf-8"), str(path)).data


_TREES: dict[Path, Any] = {}


def seed_tree(path: Path) -> Any:
    """The plain data of a shipped file (read once, copied for each mutant)."""
    if path not in _TREES:
        _TREES[path] = _load(path)
    return copy.deepcopy(_TREES[path])


def mutate(ch: Chooser, source: Path) -> tuple[bytes, list[str]]:
    """The file at `source`, damaged in its tree, its text or both."""
    ops: list[str] = []
    mode = ch.below(10)
    if mode < 3:  # the text as shipped (comments, flow style and all), damaged
        data = source.read_bytes()
    else:
        tree = seed_tree(source)
        aimed = chance(ch, 40)
        for _ in range(1 + ch.below(2) * ch.below(3)):  # one change half of the time
            for attempt in range(4):  # an op with nothing to do here gives way to another
                name, op, _ = _weighted(ch, FEATURE_OPS if aimed and attempt < 2 else TREE_OPS)
                try:
                    done = op(ch, tree)
                except (KeyError, IndexError, TypeError, AttributeError):
                    done = None  # the place was removed by an earlier op
                if done:
                    ops.append(done)
                    break
        try:
            data = dump(ch, tree).encode("utf-8", errors="surrogatepass")
        except (yaml.YAMLError, RecursionError, ValueError, TypeError) as exc:
            ops.append(f"(dump failed: {type(exc).__name__}; the original text used)")
            data = source.read_bytes()
        if mode < 7:
            return data, ops
    for _ in range(1 + ch.below(2)):
        data, done_text = text_op(ch, data)
        ops.append(done_text)
    return data, ops


TARGET_WEIGHTS = {"spec": 8, "companion": 3, "conveyor": 3, "scripted": 4, "csv": 2}
"""How often each target is drawn: specs most, as they reach the most code."""


def make_mutant(ch: Chooser, targets: Sequence[str] = TARGETS) -> Mutant:
    """One mutant of one of `targets`' shipped files."""
    target = _weighted(ch, [(t, None, TARGET_WEIGHTS[t]) for t in targets])[0]
    if target == "spec":
        name = pick(ch, sorted(SPEC_SEEDS))
        data, ops = mutate(ch, SPEC_SEEDS[name])
        return Mutant("spec", name, name, data, spec=name, ops=ops)
    if target == "companion":
        name = pick(ch, sorted(COMPANIONS))
        companion, source = COMPANIONS[name]
        data, ops = mutate(ch, source)
        return Mutant("companion", companion, companion, data, spec=name, ops=ops)
    if target == "conveyor":
        name = pick(ch, sorted(CONVEYOR_SEEDS))
        data, ops = mutate(ch, CONVEYOR_SEEDS[name])
        return Mutant("conveyor", name, f"scenarios/{name}", data, ops=ops)
    if target == "scripted":
        name = pick(ch, sorted(SCRIPTED_SEEDS))
        data, ops = mutate(ch, SCRIPTED_SEEDS[name])
        return Mutant("scripted", name, f"scenarios/{name}", data, ops=ops)
    data = CSV_SEED.read_bytes()
    ops = []
    for _ in range(1 + ch.below(3)):
        data, done = text_op(ch, data)
        ops.append(done)
    return Mutant("csv", CSV_SEED.name, f"scenarios/{CSV_SEED.name}", data, ops=ops)


def mutants(targets: Sequence[str] = TARGETS) -> Any:
    """A Hypothesis strategy of mutants of `targets`."""
    from hypothesis import strategies as st

    @st.composite
    def build(draw: Callable[[Any], Any]) -> Mutant:
        return make_mutant(HypothesisChooser(draw), targets)

    return build()
