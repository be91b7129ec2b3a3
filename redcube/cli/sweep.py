"""`redcube sweep SPEC ... --out DIR`: a campaign of runs; `redcube sweep summary DIR`."""

from __future__ import annotations

import os
import sys
import time
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from typer.core import TyperGroup

from redcube.cli.common import (
    EXIT_INVALID,
    EXIT_OK,
    err,
    fail,
    guarded,
    is_terminal,
    out,
    print_diagnostics,
)
from redcube.errors import SpecError

if TYPE_CHECKING:  # the campaign machinery is imported by the commands that use it
    from redcube.campaign.backends import Backend
    from redcube.campaign.plan import Plan
    from redcube.campaign.store import Store
    from redcube.campaign.sweep import Progress as CampaignProgress
    from redcube.campaign.sweep import SweepResult

EXIT_FAILED_JOBS = 3
EXIT_INTERRUPTED = 130
LINE_EVERY_S = 5.0
"""Without a terminal, a progress line this often."""


class _DefaultRun(TyperGroup):
    """`redcube sweep SPEC ...` means `redcube sweep run SPEC ...`; `summary` is the other."""

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:  # a click.Context
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


app = typer.Typer(
    cls=_DefaultRun,
    no_args_is_help=True,
    help=(
        "Campaigns: `redcube sweep SPEC [--scenario F]... [--seeds 1-100] [--set P=V]... "
        "[--grid P=V1,V2]... --out DIR` runs SPEC for every scenario × variant × seed, "
        "locally or on Ray, resumably, and writes reports, tables and plots; "
        "`redcube sweep summary DIR` reprints the summary; `redcube sweep paths SPEC` lists the "
        "values to override. See docs/campaigns.md."
    ),
)


class BackendName(StrEnum):
    local = "local"
    ray = "ray"


def run(
    spec: Annotated[Path, typer.Argument(help="The spec to run.")],
    out_dir: Annotated[
        Path, typer.Option("--out", help="The campaign's folder (made if missing).", metavar="DIR")
    ],
    scenario: Annotated[
        list[Path] | None,
        typer.Option(
            "--scenario", help="A scenario file; repeat for several (default: the spec's)."
        ),
    ] = None,
    seeds: Annotated[
        str | None,
        typer.Option("--seeds", help="Seeds: 1-100, 7, 1,5,9 (default: the scenario's own)."),
    ] = None,
    sets: Annotated[
        list[str] | None,
        typer.Option("--set", help="PATH=VALUE: change one value in every job.", metavar="P=V"),
    ] = None,
    grids: Annotated[
        list[str] | None,
        typer.Option(
            "--grid",
            help="PATH=V1,V2,...: one variant per value (axes multiply).",
            metavar="P=V1,V2",
        ),
    ] = None,
    duration: Annotated[
        float | None,
        typer.Option("--duration", help="Simulated seconds per run (default: the plant's)."),
    ] = None,
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs", "-j", min=1, help="Jobs at once (default: the cores, or Ray's CPUs)."
        ),
    ] = None,
    backend: Annotated[
        BackendName, typer.Option("--backend", help="local processes, or Ray tasks.")
    ] = BackendName.local,
    address: Annotated[
        str | None,
        typer.Option("--address", help="The Ray cluster (e.g. auto, HOST:6379, ray://HOST:10001)."),
    ] = None,
    job_timeout: Annotated[
        float | None,
        typer.Option(
            "--job-timeout", help="Stop a job after this many wall-clock seconds.", metavar="S"
        ),
    ] = None,
    retry_failed: Annotated[
        bool, typer.Option("--retry-failed", help="Run the jobs that failed before again.")
    ] = False,
    dry_run: Annotated[
        bool,
        typer.Option(
            "--dry-run", help="Check everything, write the plan and the variants, run nothing."
        ),
    ] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="Draw the plots.")] = True,
    debug: Annotated[
        bool, typer.Option("--debug", help="Check every block's results against its contract.")
    ] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="No progress and no summary, only problems.")
    ] = False,
) -> None:
    """Run SPEC for every scenario × variant × seed into DIR; rerun to resume."""
    from redcube.campaign.backends import CampaignError
    from redcube.campaign.plan import CampaignRequest, make_plan
    from redcube.campaign.store import prepare
    from redcube.campaign.sweep import run_sweep

    problems = []
    if address is not None and backend != BackendName.ray:
        problems.append("--address names a Ray cluster: give it with --backend ray")
    if job_timeout is not None and not job_timeout > 0:
        problems.append("--job-timeout must be > 0 seconds")
    if problems:
        raise fail("; ".join(problems))
    request = CampaignRequest(
        spec=spec,
        scenarios=tuple(scenario or ()),
        seeds=seeds,
        sets=tuple(sets or ()),
        grids=tuple(grids or ()),
        duration_s=duration,
        check_contracts=debug,
    )
    try:
        plan = make_plan(request)
        store = prepare(out_dir)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        err.print(f"{spec}: nothing was run", markup=False)
        raise typer.Exit(EXIT_INVALID) from None
    chosen = _backend(backend, address, jobs, job_timeout, store)
    if dry_run:
        _dry_run(plan, store, chosen)
    show = not quiet
    try:
        result = run_sweep(
            plan,
            store,
            chosen,
            retry_failed=retry_failed,
            command=["redcube", "sweep", *sys.argv[2:]] if sys.argv[1:2] == ["sweep"] else None,
            on_start=(lambda p, stale: _started(plan, store, chosen, p, stale)) if show else None,
            on_change=_Display(is_terminal()).update if show else None,
        )
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    except CampaignError as exc:
        raise fail(str(exc)) from None
    _finish(result, store, plots=plots, quiet=quiet)


def _backend(
    name: BackendName, address: str | None, jobs: int | None, timeout: float | None, store: Store
) -> Backend:
    from redcube.campaign.backends import CampaignError, LocalBackend, RayBackend, import_ray

    if name == BackendName.ray:
        try:
            import_ray()
        except CampaignError as exc:
            raise fail(str(exc)) from None
        return RayBackend(address=address, jobs=jobs, job_timeout=timeout)
    return LocalBackend(workers=jobs or cores(), job_timeout=timeout, log_dir=store.logs)


def cores() -> int:
    """The cores this process may run on (its affinity, where the system tells it)."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:  # not on every system
        return os.cpu_count() or 1


def _where(backend: Backend) -> str:
    from redcube.campaign.backends import LocalBackend, RayBackend

    if isinstance(backend, RayBackend):
        cluster = (
            f"the Ray cluster at {backend.address}" if backend.address else "a local Ray instance"
        )
        return f"Ray tasks on {cluster}" + (f", {backend.jobs} at once" if backend.jobs else "")
    assert isinstance(backend, LocalBackend)
    return f"{backend.workers} local worker process{'es' * (backend.workers != 1)}"


def _started(plan: Plan, store: Store, backend: Backend, p: CampaignProgress, stale: int) -> None:
    out.print(f"campaign {store.root}: {plan.describe()}", markup=False)
    if p.skipped:
        out.print(f"  {p.skipped} already done (skipped)", markup=False)
    if stale:
        out.print(
            f"  {stale} report{'s' * (stale != 1)} made with another spec, scenario, "
            "overrides, seed or duration: run again",
            markup=False,
        )
    if p.todo:
        out.print(f"  {p.todo} to run on {_where(backend)}", markup=False)


def _dry_run(plan: Plan, store: Store, backend: Backend) -> None:
    from redcube.campaign.store import CAMPAIGN, locked, write_json
    from redcube.campaign.sweep import campaign_record, describe_variants, plan_todo

    try:
        with locked(store):
            write_json(store.root / CAMPAIGN, campaign_record(plan, backend.name, None))
            for warning in describe_variants(plan, store):
                err.print(f"warning: {warning}", markup=False)
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    todo, skipped, stale = plan_todo(plan, store, retry_failed=False)
    out.print(f"campaign {store.root}: {plan.describe()} (dry run: nothing run)", markup=False)
    out.print(f"  {skipped} done, {len(todo)} to run ({stale} stale)", markup=False)
    for v in plan.variants:
        out.print(f"  variant {v.label}: {store.variants / (v.label + '.md')}", markup=False)
        for fact in v.facts:
            if fact.startswith("time:") or " step " in fact:
                out.print(f"    {fact}", markup=False)
    raise typer.Exit(EXIT_OK)


class _Display:
    """A progress bar on a terminal; otherwise a line every few seconds."""

    def __init__(self, terminal: bool) -> None:
        self.terminal = terminal
        self.bar: Progress | None = None
        self.task: Any = None
        self.last_line = 0.0
        self.ended = False

    def update(self, p: CampaignProgress) -> None:
        if self.ended:
            return
        self.ended = p.done >= p.todo
        if self.terminal:
            self._bar(p)
        elif time.monotonic() - self.last_line >= LINE_EVERY_S or self.ended:
            self.last_line = time.monotonic()
            out.print("sweep: " + _status(p), markup=False)

    def _bar(self, p: CampaignProgress) -> None:
        if self.bar is None:
            self.bar = Progress(
                TextColumn("[bold]sweep"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("jobs"),
                TimeElapsedColumn(),
                TextColumn("{task.fields[info]}"),
                transient=True,
                console=out,
            )
            self.bar.start()
            self.task = self.bar.add_task("sweep", total=p.todo, info="")
        self.bar.update(self.task, completed=p.done, info=_eta(p))
        if p.done >= p.todo:
            self.bar.stop()

    def __del__(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def _eta(p: CampaignProgress) -> str:
    left = p.remaining_s
    parts = [f"{p.running} running"]
    if p.failed:
        parts.append(f"{p.failed} failed")
    parts.append(f"about {_clock(left)} left" if left is not None else "estimating")
    return ", ".join(parts)


def _status(p: CampaignProgress) -> str:
    return f"{p.done}/{p.todo} jobs done, {_clock(p.elapsed_s)} elapsed; " + _eta(p)


def _finish(result: SweepResult, store: Store, *, plots: bool, quiet: bool) -> None:
    from redcube.campaign.backends import CampaignError
    from redcube.campaign.plots import draw
    from redcube.campaign.summary import summarise, write_summary

    if result.interrupted:
        err.print(
            f"interrupted: {result.ran} job{'s' * (result.ran != 1)} finished in this session; "
            f"every finished report is kept in {store.root}; run the same command to go on",
            markup=False,
        )
    nothing = result.ran == 0 and not result.interrupted
    summary_exists = (store.root / "summary.md").is_file()
    if nothing and summary_exists:
        if not quiet:
            out.print(
                f"nothing to do: all {result.total} jobs of this campaign are done in {store.root}"
                f" ({result.failed} failed); `redcube sweep summary {store.root}` reprints the "
                "summary",
                markup=False,
            )
        raise typer.Exit(EXIT_FAILED_JOBS if result.failed else EXIT_OK)
    summary = summarise(store)
    written: list[str] = []
    if summary is not None:
        written = write_summary(store, summary)
        if plots and not result.interrupted:
            try:
                figures = draw(summary.reports, summary.planned, store.plots)
            except CampaignError as exc:
                err.print(f"warning: no plots: {exc}", markup=False)
                figures = []
            if figures:
                written.append(f"{store.plots}{os.sep} ({len(figures)} files)")
        if not quiet:
            out.print(_headline(summary.markdown), markup=False)
    if not quiet:
        out.print(
            f"{result.ran} job{'s' * (result.ran != 1)} run in {_clock(result.wall_s)}, "
            f"{result.skipped} skipped, {result.failed} failed of {result.total}; "
            f"wrote {', '.join(written)}",
            markup=False,
        )
    if result.interrupted:
        raise typer.Exit(EXIT_INTERRUPTED)
    raise typer.Exit(EXIT_FAILED_JOBS if result.failed else EXIT_OK)


def _headline(markdown: str) -> str:
    """The summary's first table and its failures: what a person wants to see at the end."""
    sections = markdown.split("\n## ")
    keep = [s for s in sections[1:] if s.startswith(("Red cubes", "Plant figures", "Failures"))]
    return "\n".join(["## " + s.strip() + "\n" for s in keep]).strip()


def summary_cmd(
    folder: Annotated[
        Path, typer.Argument(help="A campaign's folder (--out of a sweep).", metavar="DIR")
    ],
    plots: Annotated[
        bool, typer.Option("--plots", help="Draw the plots again too (into DIR/plots).")
    ] = False,
    plots_dir: Annotated[
        Path | None,
        typer.Option("--plots-dir", help="Draw the plots into this folder instead.", metavar="DIR"),
    ] = None,
) -> None:
    """Aggregate DIR's reports again: rewrite summary.csv and summary.md, and print it."""
    from redcube.campaign.backends import CampaignError
    from redcube.campaign.plots import draw
    from redcube.campaign.store import Store, read_json
    from redcube.campaign.summary import summarise, write_summary

    if not folder.is_dir() or read_json(folder / "campaign.json") is None:
        raise fail(f"{folder}: not a campaign folder (no campaign.json): give the --out of a sweep")
    store = Store(folder)
    summary = summarise(store)
    if summary is None:
        raise fail(f"{folder}: campaign.json cannot be read")
    try:
        write_summary(store, summary)
    except OSError as exc:
        raise fail(f"cannot write the summary in {folder}: {exc.strerror or exc}") from None
    out.print(summary.markdown.rstrip("\n"), markup=False)
    if plots or plots_dir is not None:
        target = plots_dir if plots_dir is not None else store.plots
        try:
            figures = draw(summary.reports, summary.planned, target)
        except (CampaignError, OSError) as exc:
            raise fail(f"no plots: {exc}") from None
        err.print(f"{len(figures)} plot files in {target}", markup=False)
    raise typer.Exit(EXIT_OK)


def paths_cmd(
    spec: Annotated[Path, typer.Argument(help="The spec whose values to list.")],
) -> None:
    """List the override PATHs of SPEC's periods, initial memory, block and device
    parameters, each with its value now (any other key can be named too)."""
    from redcube.campaign.overrides import listing
    from redcube.spec.source import load_yaml
    from redcube.spec.templates import expanded

    try:
        doc = expanded(load_yaml(spec))
    except SpecError as exc:
        print_diagnostics(exc.diagnostics)
        raise typer.Exit(EXIT_INVALID) from None
    for path, value in listing(doc.data):
        out.print(f"{path}={_flow(value)}", markup=False)
    raise typer.Exit(EXIT_OK)


def _flow(value: Any) -> str:
    import json

    return json.dumps(value, separators=(", ", ": ")) if not isinstance(value, str) else value


app.command("run")(guarded(run))
app.command("summary")(guarded(summary_cmd))
app.command("paths")(guarded(paths_cmd))
