"""Running one job, the same way whatever runs it (a local process pool or a Ray task).

`run_job(job)` builds the job's variant from the spec text it carries, runs it with
`run_system` exactly as `redcube run --seed N --scenario F --report` would, and returns the
run's report with a `job` section: its key, overrides, fingerprint, status (`ok` or
`failed`), the cause of a failure, and the variant's derived figures. It never raises for a
problem of the job's own: a job that fails is a record saying why. A worker process keeps
the variants it has built, so a thousand seeds of one variant build it once.
"""

from __future__ import annotations

import os
import platform
import time
from collections import OrderedDict
from pathlib import Path
from typing import Any

from redcube import __version__
from redcube.campaign.overrides import apply
from redcube.campaign.plan import Job
from redcube.campaign.variant import scenario_file
from redcube.errors import SpecError
from redcube.runtime.faults import internal_fault
from redcube.runtime.session import RunOptions, run_system
from redcube.spec import ir
from redcube.spec.load import check_doc
from redcube.spec.source import parse_yaml
from redcube.spec.templates import expanded

OK_OUTCOMES = ("finished", "duration")
"""Run outcomes of a job that succeeded; `error` fails it; `interrupted` is not a result."""
_CACHE_SIZE = 8
_systems: OrderedDict[str, ir.System] = OrderedDict()


def _system(job: Job) -> tuple[ir.System, float]:
    """The job's checked variant (built once per worker process), and the seconds it took."""
    key = job.variant_id
    if key in _systems:
        _systems.move_to_end(key)
        return _systems[key], 0.0
    start = time.perf_counter()
    doc = apply(expanded(parse_yaml(job.spec_text, job.spec_file)), job.spec_overrides)
    result = check_doc(doc, load_code=True)
    if not result.ok or result.system is None:
        raise SpecError(result.errors)
    _systems[key] = result.system
    if len(_systems) > _CACHE_SIZE:
        _systems.popitem(last=False)
    return result.system, time.perf_counter() - start


def run_job(job: Job) -> dict[str, Any]:
    """The job's report with its `job` section; never raises for the job's own problems."""
    start = time.perf_counter()
    build_s = 0.0
    facts: tuple[str, ...] = ()
    try:
        system, build_s = _system(job)
        facts = tuple(str(f) for f in system.facts)
        scenario = None if job.scenario_file is None else Path(job.scenario_file)
        with scenario_file(system, scenario, job.scenario_overrides) as path:
            options = RunOptions(
                seed=job.seed,
                duration_s=job.duration_s,
                scenario=path,
                check_contracts=job.check_contracts,
            )
            report = run_system(system, options).report
        outcome = report["outcome"]
        if outcome in OK_OUTCOMES:
            status, failure = "ok", None
        elif outcome == "interrupted":
            status, failure = "interrupted", None
        else:
            status, failure = "failed", "error"
        message = report.get("message")
    except SpecError as exc:
        report = {}
        status, failure = "failed", "invalid"
        message = "\n".join(d.render(with_excerpt=False) for d in exc.diagnostics)
    except Exception as exc:
        report = {}
        status, failure = "failed", "error"
        message = internal_fault(exc)
    report.setdefault("outcome", "error")
    report.setdefault("message", message)
    report["job"] = job_section(job, status, failure, message) | {
        "facts": list(facts),
        "build_s": round(build_s, 3),
        "elapsed_s": round(time.perf_counter() - start, 3),
        "host": platform.node(),
        "pid": os.getpid(),
        "redcube": __version__,
    }
    return report


def job_section(job: Job, status: str, failure: str | None, message: str | None) -> dict[str, Any]:
    """What a record says about its job, whoever wrote it (the job, or the driver after a
    crash or a timeout)."""
    return {
        "key": job.key,
        "scenario": job.scenario,
        "variant": job.variant,
        "seed": job.seed,
        "overrides": {o.path: o.value for o in job.overrides},
        "coordinates": {p: v for p, v in job.coordinates},
        "duration_s": job.duration_s,
        "fingerprint": job.fingerprint,
        "status": status,
        "failure": failure,
        "message": message,
    }


def failed_record(job: Job, failure: str, message: str) -> dict[str, Any]:
    """The record of a job that left no report (its worker died, or it timed out)."""
    return {
        "spec": job.spec_file,
        "seed": job.seed,
        "outcome": "error",
        "message": message,
        "job": job_section(job, "failed", failure, message),
    }
