"""A campaign's plan: the spec, its variants, the scenarios and seeds, and the jobs between them.

`make_plan` reads what the user asked for (`CampaignRequest`), checks all of it before any
job starts — the seeds, every override, every variant of the spec as `redcube validate`
would, every scenario against the plant as `redcube run` would — and returns the jobs, the
cross product scenarios × variants × seeds, each a plain value a worker can run anywhere.
Every problem found is one located diagnostic of one SpecError.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from redcube import __version__
from redcube.campaign.overrides import (
    Axis,
    Override,
    apply,
    blame,
    check_distinct,
    read_grids,
    read_sets,
)
from redcube.campaign.variant import scenario_file
from redcube.errors import Diagnostic, Location, SpecError
from redcube.runtime.session import RunOptions, plant_request
from redcube.spec import ir
from redcube.spec.load import CheckResult, check_doc
from redcube.spec.source import LocatedDoc, load_yaml
from redcube.spec.templates import expanded

MAX_JOBS = 100_000
"""A campaign larger than this is refused: its reports alone would fill a folder badly."""
MAX_SEED = 2**63 - 1
OWN_SEED = "own"
"""The key part of a job that runs with its scenario's own seed (no --seeds given)."""


@dataclass(frozen=True)
class CampaignRequest:
    """What the user asked for, as given on the command line."""

    spec: Path
    scenarios: tuple[Path, ...] = ()
    seeds: str | None = None
    sets: tuple[str, ...] = ()
    grids: tuple[str, ...] = ()
    duration_s: float | None = None
    check_contracts: bool = False


@dataclass(frozen=True)
class ScenarioRef:
    """A scenario of the campaign: its label in job keys and its file (None: the spec's
    own, which may itself be none)."""

    label: str
    path: Path | None


@dataclass(frozen=True)
class Variant:
    """One assignment of the grid's values (with every --set): a spec of its own."""

    label: str
    overrides: tuple[Override, ...]
    assignment: tuple[tuple[str, Any], ...]  # (grid PATH, value), the variant's coordinates
    facts: tuple[str, ...] = ()


@dataclass(frozen=True)
class Job:
    """One run: spec (its text, read once), overrides, scenario, seed. Plain data, so a
    process pool or a Ray cluster can run it; its result depends on nothing else."""

    key: str
    scenario: str
    variant: str
    seed: int | None
    spec_file: str
    spec_text: str
    overrides: tuple[Override, ...]
    scenario_file: str | None
    duration_s: float | None
    check_contracts: bool
    fingerprint: str
    variant_id: str  # the spec text and its overrides, hashed: one System per variant
    coordinates: tuple[tuple[str, Any], ...] = ()

    @property
    def spec_overrides(self) -> tuple[Override, ...]:
        return tuple(o for o in self.overrides if o.where == "spec")

    @property
    def scenario_overrides(self) -> tuple[Override, ...]:
        return tuple(o for o in self.overrides if o.where == "scenario")


@dataclass
class Plan:
    request: CampaignRequest
    spec_file: Path
    scenarios: tuple[ScenarioRef, ...]
    variants: tuple[Variant, ...]
    jobs: tuple[Job, ...]
    columns: tuple[str, ...]  # the override PATHs, in the order given (--set, then --grid)
    systems: dict[str, ir.System] = field(default_factory=dict)  # variant label → System
    checks: dict[str, CheckResult] = field(default_factory=dict)

    def describe(self) -> str:
        n_s, n_v, n_j = len(self.scenarios), len(self.variants), len(self.jobs)
        seeds = len({j.seed for j in self.jobs})
        return (
            f"{n_s} scenario{'s' * (n_s != 1)} × {n_v} variant{'s' * (n_v != 1)} × "
            f"{seeds} seed{'s' * (seeds != 1)} = {n_j} job{'s' * (n_j != 1)}"
        )


def parse_seeds(text: str) -> list[int]:
    """`1-100`, `3`, `1,5,9` or `1-10,20-30` → the seeds, in order; SpecError otherwise."""
    where = Location(f"--seeds {text}")
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        match = re.fullmatch(r"(\d+)(?:\s*-\s*(\d+))?", part)
        if match is None:
            raise SpecError(
                [
                    Diagnostic(
                        where,
                        f"cannot read '{part}' as seeds",
                        hint="seeds are whole numbers >= 0: 7, 1-100, 1,5,9 or 1-10,20-30",
                    )
                ]
            )
        lo, hi = int(match.group(1)), int(match.group(2) or match.group(1))
        if hi < lo:
            raise SpecError(
                [Diagnostic(where, f"the range {part} runs backwards", hint=f"write {hi}-{lo}")]
            )
        if hi > MAX_SEED:
            raise SpecError([Diagnostic(where, f"seed {hi} is larger than {MAX_SEED}")])
        if hi - lo + 1 + len(seeds) > MAX_JOBS:
            raise SpecError([Diagnostic(where, f"more than {MAX_JOBS} seeds")])
        for seed in range(lo, hi + 1):
            if seed in seeds:
                raise SpecError([Diagnostic(where, f"seed {seed} is listed twice")])
            seeds.append(seed)
    return seeds


def _sha(text: str | bytes) -> str:
    data = text.encode("utf-8") if isinstance(text, str) else text
    return hashlib.sha256(data).hexdigest()


def _code_beside(spec: Path) -> dict[str, str]:
    """The Python files beside the spec (its blocks, its plant) by name → content hash, so
    a finished job is rerun when its code has changed."""
    out = {}
    for path in sorted(spec.resolve().parent.glob("*.py")):
        try:
            out[path.name] = _sha(path.read_bytes())
        except OSError:
            continue
    return out


def slug(text: str) -> str:
    """`text` as a file-name part: letters, digits and `._+-=` kept, the rest `_`."""
    out = re.sub(r"[^A-Za-z0-9._+=-]+", "_", text).strip("_.") or "_"
    return out[:60]


def _labels(names: Sequence[str]) -> list[str]:
    """Unique labels: a repeated name gets ~2, ~3, ..."""
    out, seen = [], {}
    for name in names:
        n = seen.get(name, 0) + 1
        seen[name] = n
        out.append(name if n == 1 else f"{name}~{n}")
    return out


def _axis_names(axes: Sequence[Axis]) -> list[str]:
    """The shortest tail of each grid PATH that tells the axes apart (`gain`, `c1.period_ms`)."""
    parts = [a.path.split(".") for a in axes]
    names = []
    for i, segs in enumerate(parts):
        for n in range(1, len(segs) + 1):
            tail = segs[-n:]
            if all(other[-n:] != tail for j, other in enumerate(parts) if j != i):
                break
        names.append(".".join(tail))
    return names


def _scenario_refs(
    request: CampaignRequest, doc: LocatedDoc, problems: list[Diagnostic]
) -> tuple[ScenarioRef, ...]:
    if not request.scenarios:
        plant = doc.data.get("plant")
        own = plant.get("scenario") if isinstance(plant, dict) else None
        return (ScenarioRef(slug(Path(own).stem) if isinstance(own, str) else "none", None),)
    paths = []
    for path in request.scenarios:
        try:
            found = path.is_file()
            exists = path.exists()
        except (OSError, ValueError) as exc:
            problems.append(Diagnostic(Location(str(path)), f"scenario path is not usable: {exc}"))
            continue
        if not found:
            what = "is not a file" if exists else "not found"
            problems.append(Diagnostic(Location(str(path)), f"scenario file {what}"))
            continue
        if path.resolve() in [p.resolve() for p in paths]:
            problems.append(Diagnostic(Location(str(path)), "scenario given twice"))
            continue
        paths.append(path)
    labels = _labels([slug(p.stem) for p in paths])
    return tuple(ScenarioRef(label, p) for label, p in zip(labels, paths, strict=True))


def _variants(sets: list[Override], axes: list[Axis]) -> list[Variant]:
    if not axes:
        return [Variant("base", tuple(sets), ())]
    names = _axis_names(axes)
    combos = list(itertools.product(*(a.values for a in axes)))
    if len(combos) > MAX_JOBS:
        raise SpecError([Diagnostic(Location("--grid"), f"more than {MAX_JOBS} variants")])
    raw = [
        ",".join(f"{n}={slug(o.text)}" for n, o in zip(names, combo, strict=True))
        for combo in combos
    ]
    labels = [label if len(label) <= 120 else label[:100] + "-" + _sha(label)[:8] for label in raw]
    labels = _labels(labels)
    return [
        Variant(
            label,
            tuple(sets) + tuple(combo),
            tuple((a.path, o.value) for a, o in zip(axes, combo, strict=True)),
        )
        for label, combo in zip(labels, combos, strict=True)
    ]


def make_plan(request: CampaignRequest) -> Plan:
    """Check everything and list the jobs; SpecError with every problem otherwise."""
    problems: list[Diagnostic] = []
    seeds: list[int | None] = [None]
    if request.seeds is not None:
        try:
            seeds = list(parse_seeds(request.seeds))
        except SpecError as exc:
            problems += exc.diagnostics
    if request.duration_s is not None and not request.duration_s > 0:
        problems.append(Diagnostic(Location("--duration"), "the duration must be > 0 s"))
    doc = _spec_doc(request.spec)
    scenarios = _scenario_refs(request, doc, problems)
    sets: list[Override] = []
    axes: list[Axis] = []
    for read, texts in ((read_sets, request.sets), (read_grids, request.grids)):
        try:
            got = read(texts, doc.data)
        except SpecError as exc:
            problems += exc.diagnostics
            continue
        if read is read_sets:
            sets = got
        else:
            axes = got
    if not problems:
        try:
            check_distinct(sets, axes)
        except SpecError as exc:
            problems += exc.diagnostics
    if problems:
        raise SpecError(problems)
    variants = _variants(sets, axes)
    if len(variants) * len(scenarios) * len(seeds) > MAX_JOBS:
        raise SpecError([Diagnostic(Location("--seeds"), f"more than {MAX_JOBS} jobs")])
    plan = Plan(request, request.spec, scenarios, (), (), _columns(sets, axes))
    checked = []
    for variant in variants:
        system, result = _check_variant(doc, variant, problems)
        if system is None:
            continue
        plan.systems[variant.label] = system
        plan.checks[variant.label] = result
        facts = tuple(str(f) for f in system.facts)
        checked.append(Variant(variant.label, variant.overrides, variant.assignment, facts))
        for scenario in scenarios:
            problems += _check_scenario(system, scenario, variant)
    if problems:
        raise SpecError(problems)
    plan.variants = tuple(checked)
    plan.jobs = tuple(_jobs(request, doc, scenarios, plan.variants, seeds, plan.systems))
    return plan


def _spec_doc(spec: Path) -> LocatedDoc:
    doc = expanded(load_yaml(spec))  # overrides name the paths of the instances' bodies
    if not isinstance(doc.data, dict):
        raise SpecError([Diagnostic(Location(str(spec), 1, 1), "a spec is a mapping of keys")])
    return doc


def _columns(sets: Sequence[Override], axes: Sequence[Axis]) -> tuple[str, ...]:
    return tuple(dict.fromkeys([*(o.path for o in sets), *(a.path for a in axes)]))


def _check_variant(
    doc: LocatedDoc, variant: Variant, problems: list[Diagnostic]
) -> tuple[ir.System | None, CheckResult]:
    try:
        changed = apply(doc, variant.overrides)
    except SpecError as exc:
        problems += exc.diagnostics
        return None, CheckResult(doc.file, None, [])
    result = check_doc(changed, load_code=False)
    if result.ok and result.system is not None:
        return result.system, result
    errors = blame(result.errors, doc, variant.overrides)
    if variant.assignment:
        name = ", ".join(f"{p}={v!r}" for p, v in variant.assignment)
        errors = [
            Diagnostic(d.location, f"{d.message} (in the variant {name})", d.severity, d.hint)
            for d in errors
        ]
    problems += errors
    return None, result


def _check_scenario(system: ir.System, scenario: ScenarioRef, variant: Variant) -> list[Diagnostic]:
    """The problems `redcube run` would refuse this variant on this scenario with."""
    changes = [o for o in variant.overrides if o.where == "scenario"]
    if system.plant is None:
        if scenario.path is not None or changes:
            option = "--scenario" if scenario.path is not None else changes[0].option
            return [Diagnostic(Location(option), "the spec has no plant to read a scenario")]
        return []
    cls = system.plant.cls
    if changes and cls is not None and not cls.accepts_scenario:
        model = system.plant.model
        return [Diagnostic(Location(changes[0].option), f"plant '{model}' reads no scenario file")]
    try:
        with scenario_file(system, scenario.path, changes) as path:
            plant_request(system, RunOptions(scenario=path))
    except SpecError as exc:
        return list(exc.diagnostics)
    return []


def _scenario_sha(path: Path | None, system: ir.System) -> str | None:
    """The content of the scenario a job reads (the spec's own when none is given)."""
    if path is None and system.plant is not None and system.plant.scenario:
        path = Path(system.plant.scenario)
    if path is None:
        return None
    try:
        return _sha(path.read_bytes())
    except OSError:
        return None


def _jobs(
    request: CampaignRequest,
    doc: LocatedDoc,
    scenarios: Sequence[ScenarioRef],
    variants: Sequence[Variant],
    seeds: Sequence[int | None],
    systems: dict[str, ir.System],
) -> list[Job]:
    spec_file = str(Path(request.spec).resolve())
    spec_sha = _sha(doc.text)
    code = _code_beside(request.spec)
    jobs = []
    for scenario in scenarios:
        scen_path = str(scenario.path.resolve()) if scenario.path is not None else None
        for variant in variants:
            scen_sha = _scenario_sha(scenario.path, systems[variant.label])
            for seed in seeds:
                key = f"{scenario.label}/{variant.label}/seed-{OWN_SEED if seed is None else seed}"
                identity = {
                    "spec": spec_sha,
                    "code": code,
                    "scenario": scen_sha,
                    "overrides": [
                        [o.where, list(map(list, o.targets)), o.value] for o in variant.overrides
                    ],
                    "seed": seed,
                    "duration_s": request.duration_s,
                    "contracts": request.check_contracts,
                    "redcube": __version__,
                }
                jobs.append(
                    Job(
                        key=key,
                        scenario=scenario.label,
                        variant=variant.label,
                        seed=seed,
                        spec_file=spec_file,
                        spec_text=doc.text,
                        overrides=variant.overrides,
                        scenario_file=scen_path,
                        duration_s=request.duration_s,
                        check_contracts=request.check_contracts,
                        fingerprint=_sha(json.dumps(identity, sort_keys=True, default=str)),
                        variant_id=_sha(json.dumps([spec_sha, identity["overrides"]], default=str)),
                        coordinates=variant.assignment,
                    )
                )
    return jobs
