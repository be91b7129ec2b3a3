"""Running a plan into its folder: skip what is done, run the rest, keep every result.

`run_sweep` writes the plan (`campaign.json`) and each variant's description, finds the
jobs whose report is already in the folder with the same fingerprint (finished before, so
skipped), hands the others to the backend, and writes each report the moment it arrives.
Whatever stops the campaign — Ctrl-C, a killed driver — every report written stays, and
the same command later runs only what is missing.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from redcube import __version__
from redcube.campaign.backends import Backend
from redcube.campaign.plan import Job, Plan
from redcube.campaign.store import CAMPAIGN, Store, locked, write_json
from redcube.export.diagrams import ExportError
from redcube.export.docs import write_docs


@dataclass
class Progress:
    """Where a campaign stands; `on_change` is called after every event and every tick."""

    total: int
    skipped: int
    todo: int
    done: int = 0
    failed: int = 0
    running: int = 0
    started_at: float = field(default_factory=time.monotonic)
    startups: list[float] = field(default_factory=list)

    @property
    def elapsed_s(self) -> float:
        return time.monotonic() - self.started_at

    @property
    def remaining_s(self) -> float | None:
        """An estimate from this session's pace (None before the first job ends)."""
        if self.done == 0:
            return None
        return self.elapsed_s / self.done * (self.todo - self.done)


@dataclass
class SweepResult:
    total: int
    skipped: int
    ran: int
    failed: int  # failed among all the campaign's jobs (this session's and earlier ones)
    interrupted: bool
    stale: int
    wall_s: float
    startups: list[float]


def job_status(store: Store, job: Job) -> str:
    """`missing`, `stale` (a report from another spec, overrides, ...), `ok` or `failed`."""
    report = store.read_report(job.key)
    if report is None:
        return "missing"
    section = report.get("job")
    if not isinstance(section, dict) or section.get("fingerprint") != job.fingerprint:
        return "stale"
    return "ok" if section.get("status") == "ok" else "failed"


def campaign_record(plan: Plan, backend: str, command: list[str] | None) -> dict[str, Any]:
    request = plan.request
    return {
        "redcube": __version__,
        "command": command,
        "spec": str(request.spec),
        "scenarios": {s.label: str(s.path) if s.path else None for s in plan.scenarios},
        "seeds": request.seeds,
        "sets": list(request.sets),
        "grids": list(request.grids),
        "duration_s": request.duration_s,
        "backend": backend,
        "columns": list(plan.columns),
        "variants": {
            v.label: {
                "overrides": {o.path: o.value for o in v.overrides},
                "coordinates": {p: val for p, val in v.assignment},
            }
            for v in plan.variants
        },
        "jobs": [
            {
                "key": j.key,
                "scenario": j.scenario,
                "variant": j.variant,
                "seed": j.seed,
                "fingerprint": j.fingerprint,
            }
            for j in plan.jobs
        ],
    }


def describe_variants(plan: Plan, store: Store) -> list[str]:
    """Write each variant's overrides, derived figures and formal description (once per
    variant: an unchanged one is not written again); returns the warnings."""
    warnings: list[str] = []
    by_label = {j.variant: j for j in plan.jobs}
    for v in plan.variants:
        job = by_label.get(v.label)
        info = {
            "label": v.label,
            "variant_id": job.variant_id if job else None,
            "overrides": {o.path: o.value for o in v.overrides},
            "coordinates": {p: val for p, val in v.assignment},
            "facts": list(v.facts),
        }
        path = store.variants / f"{v.label}.json"
        text = store.variants / f"{v.label}.md"
        try:
            same = json.loads(path.read_text(encoding="utf-8")) == info and text.is_file()
        except (OSError, ValueError):
            same = False
        if same:
            continue
        system = plan.systems[v.label]
        try:
            written = write_docs(
                system, plan.checks[v.label].diagnostics, plan.spec_file, text, "md"
            )
            warnings += written.warnings
        except ExportError as exc:
            warnings.append(f"variant {v.label}: no description written: {exc}")
        write_json(path, info)
    return warnings


class _Sink:
    """The backend's events: store each report, keep the progress, tell the user."""

    def __init__(
        self, store: Store, progress: Progress, on_change: Callable[[Progress], None] | None
    ) -> None:
        self.store = store
        self.progress = progress
        self.on_change = on_change

    def job_started(self, job: Job) -> None:
        self.progress.running += 1
        self._changed()

    def job_done(self, job: Job, record: dict[str, Any]) -> None:
        self.progress.running = max(0, self.progress.running - 1)
        status = record.get("job", {}).get("status")
        if status == "interrupted":  # not a result: the job runs again next time
            self._changed()
            return
        self.store.write_report(job.key, record)
        self.progress.done += 1
        if status != "ok":
            self.progress.failed += 1
        self._changed()

    def worker_ready(self, seconds: float) -> None:
        self.progress.startups.append(seconds)

    def tick(self) -> None:
        self._changed()

    def _changed(self) -> None:
        if self.on_change is not None:
            self.on_change(self.progress)


def clear_leftovers(store: Store) -> None:
    """Remove the temporary files of reports whose writing was cut short (never a report)."""
    if store.jobs.is_dir():
        for path in store.jobs.rglob(".*.tmp"):
            path.unlink(missing_ok=True)


def plan_todo(plan: Plan, store: Store, *, retry_failed: bool) -> tuple[list[Job], int, int]:
    """The jobs to run, how many are skipped as done, how many reports are stale."""
    todo, skipped, stale = [], 0, 0
    for job in plan.jobs:
        status = job_status(store, job)
        if status == "ok" or (status == "failed" and not retry_failed):
            skipped += 1
            continue
        stale += status == "stale"
        todo.append(job)
    return todo, skipped, stale


def run_sweep(
    plan: Plan,
    store: Store,
    backend: Backend,
    *,
    retry_failed: bool = False,
    command: list[str] | None = None,
    on_start: Callable[[Progress, int], None] | None = None,
    on_change: Callable[[Progress], None] | None = None,
) -> SweepResult:
    """Run the plan's unfinished jobs into `store`; KeyboardInterrupt is caught and reported
    as `interrupted` once the workers are stopped (every finished report kept)."""
    start = time.monotonic()
    interrupted = False
    progress = Progress(total=len(plan.jobs), skipped=0, todo=0)
    stale = 0
    with locked(store):
        try:
            clear_leftovers(store)
            write_json(store.root / CAMPAIGN, campaign_record(plan, backend.name, command))
            describe_variants(plan, store)
            todo, skipped, stale = plan_todo(plan, store, retry_failed=retry_failed)
            progress = Progress(total=len(plan.jobs), skipped=skipped, todo=len(todo))
            if on_start is not None:
                on_start(progress, stale)
            if todo:
                backend.run(todo, _Sink(store, progress, on_change))
        except KeyboardInterrupt:
            interrupted = True
    failed = sum(job_status(store, j) == "failed" for j in plan.jobs)
    return SweepResult(
        total=len(plan.jobs),
        skipped=progress.skipped,
        ran=progress.done,
        failed=failed,
        interrupted=interrupted,
        stale=stale,
        wall_s=time.monotonic() - start,
        startups=list(progress.startups),
    )


def reports(store: Store, jobs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The reports of these jobs that are in the folder and made by this very job (same
    fingerprint), in the given order."""
    out = []
    for job in jobs:
        report = store.read_report(job["key"])
        section = report.get("job") if report is not None else None
        if isinstance(section, dict) and section.get("fingerprint") == job.get("fingerprint"):
            out.append(report)
    return out


def campaign_jobs(store: Store) -> list[dict[str, Any]] | None:
    """The jobs of the folder's campaign (key, scenario, variant, seed, fingerprint)."""
    data = store.campaign()
    if data is None:
        return None
    return [j for j in data.get("jobs", []) if isinstance(j, dict) and "key" in j]
