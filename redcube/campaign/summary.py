"""Aggregating a campaign: one CSV row per job, and a Markdown page per scenario × variant.

The conveyor cell's reports carry cube counts and records; for them the tables give the
red cubes binned with a 95 % confidence interval (Wilson's score interval on the cubes of
the group's successful jobs, pooled), the other cubes binned and the grasp error. Any
other plant's report carries its own summary; its numeric entries (nested ones as
`a.b`) are tabled instead, so a campaign of any spec on any plant has its figures.
"""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from redcube.campaign.store import Store, write_atomic
from redcube.campaign.sweep import campaign_jobs, reports

Z95 = 1.959963984540054
"""The standard normal quantile of a two-sided 95 % interval."""
CUBE_COUNTS = (
    "targets_spawned",
    "targets_binned",
    "targets_missed",
    "targets_dropped",
    "non_targets_spawned",
    "non_targets_binned",
)
PLANT_SKIP = {"model", "seed", "cubes"}
"""Plant summary entries that are not figures of the run."""
MAX_PLANT_DEPTH = 3


def wilson(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson's score interval for a proportion; (nan, nan) for no trials."""
    if trials <= 0:
        return math.nan, math.nan
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def is_cell(report: dict[str, Any]) -> bool:
    plant = report.get("plant")
    return isinstance(plant, dict) and "targets_spawned" in plant


def grasp_errors(report: dict[str, Any]) -> list[float]:
    """The grasp errors (mm) of the run's red cubes that were grasped."""
    cubes = (report.get("plant") or {}).get("cubes") or []
    return [
        float(c["grasp_error_mm"])
        for c in cubes
        if c.get("target") and isinstance(c.get("grasp_error_mm"), (int, float))
    ]


def plant_figures(report: dict[str, Any]) -> dict[str, float | int]:
    """The numeric entries of a plant's own summary, nested keys joined by dots."""
    out: dict[str, float | int] = {}

    def walk(node: Any, prefix: str, depth: int) -> None:
        if isinstance(node, dict):
            if depth > MAX_PLANT_DEPTH:
                return
            for k, v in node.items():
                if depth == 0 and k in PLANT_SKIP:
                    continue
                walk(v, f"{prefix}.{k}" if prefix else str(k), depth + 1)
        elif isinstance(node, (int, float)) and not isinstance(node, bool):
            if math.isfinite(node):
                out[prefix] = node

    walk(report.get("plant") or {}, "", 0)
    return out


def outcome_of(report: dict[str, Any]) -> str:
    """finished, duration, error, invalid, crash or timeout."""
    job = report.get("job") or {}
    failure = job.get("failure")
    if failure in ("crash", "timeout", "invalid"):
        return failure
    return str(report.get("outcome"))


def _value(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, (dict, list)):
        return json.dumps(value, separators=(",", ":"))
    return str(value)


def rows(found: Sequence[dict[str, Any]], columns: Sequence[str]) -> list[dict[str, Any]]:
    """One row per job report: keys, overrides, counts or plant figures, times, p99s."""
    subsystems = sorted({s for r in found for s in (r.get("subsystems") or {})})
    cell = any(is_cell(r) for r in found)
    out = []
    for r in found:
        job = r.get("job") or {}
        plant = r.get("plant") or {}
        row: dict[str, Any] = {
            "key": job.get("key"),
            "scenario": job.get("scenario"),
            "variant": job.get("variant"),
            "seed": r.get("seed", job.get("seed")),
        }
        overrides = job.get("overrides") or {}
        for c in columns:
            row[c] = _value(overrides.get(c))
        row["status"] = job.get("status")
        row["outcome"] = outcome_of(r)
        if cell:
            for k in CUBE_COUNTS:
                row[k] = plant.get(k)
            errors = grasp_errors(r)
            row["median_grasp_error_mm"] = round(statistics.median(errors), 3) if errors else None
        row["sim_time_s"] = r.get("sim_time_s")
        row["wall_time_s"] = r.get("wall_time_s")
        row["real_time_factor"] = r.get("real_time_factor")
        timing = r.get("subsystems") or {}
        for s in subsystems:
            t = timing.get(s) or {}
            row[f"p99_ms.{s}"] = (t.get("compute_ms") or {}).get("p99")
        if not cell:
            for k, v in plant_figures(r).items():
                row[f"plant.{k}"] = v
        row["message"] = (str(r.get("message") or job.get("message") or "").splitlines() or [""])[0]
        out.append(row)
    return out


def to_csv(table: Sequence[dict[str, Any]]) -> str:
    header: list[str] = []
    for row in table:
        header += [k for k in row if k not in header]
    # the message last: it is the widest and least often set
    if "message" in header:
        header.remove("message")
        header.append("message")
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=header, lineterminator="\n")
    writer.writeheader()
    for row in table:
        writer.writerow({k: "" if row.get(k) is None else row.get(k) for k in header})
    return buf.getvalue()


# -- groups -------------------------------------------------------------------------------------
@dataclass
class Group:
    scenario: str
    variant: str
    reports: list[dict[str, Any]]
    planned: int

    @property
    def ok(self) -> list[dict[str, Any]]:
        return [r for r in self.reports if (r.get("job") or {}).get("status") == "ok"]

    @property
    def failed(self) -> list[dict[str, Any]]:
        return [r for r in self.reports if (r.get("job") or {}).get("status") != "ok"]

    def count(self, key: str) -> int:
        return sum(int((r.get("plant") or {}).get(key) or 0) for r in self.ok)

    def binned(self) -> tuple[int, int, float, float, float]:
        """Red cubes binned, spawned, the rate and its 95 % interval."""
        k, n = self.count("targets_binned"), self.count("targets_spawned")
        lo, hi = wilson(k, n)
        return k, n, (k / n if n else math.nan), lo, hi

    def grasp_errors(self) -> list[float]:
        return [e for r in self.ok for e in grasp_errors(r)]


def groups(found: Sequence[dict[str, Any]], planned: Sequence[dict[str, Any]]) -> list[Group]:
    """Reports by (scenario, variant), in the plan's order."""
    by: OrderedDict[tuple[str, str], Group] = OrderedDict()
    for job in planned:
        key = (str(job.get("scenario")), str(job.get("variant")))
        if key not in by:
            by[key] = Group(*key, [], 0)
        by[key].planned += 1
    for r in found:
        job = r.get("job") or {}
        key = (str(job.get("scenario")), str(job.get("variant")))
        if key not in by:
            by[key] = Group(*key, [], 0)
        by[key].reports.append(r)
    return list(by.values())


# -- Markdown -----------------------------------------------------------------------------------
def _table(header: Sequence[str], body: Iterable[Sequence[Any]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in body:
        lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |")
    return lines


def _pct(x: float) -> str:
    return "–" if math.isnan(x) else f"{100 * x:.1f} %"


def _num(x: float | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:.0f}"


def to_markdown(
    found: Sequence[dict[str, Any]],
    planned: Sequence[dict[str, Any]],
    campaign: dict[str, Any],
) -> str:
    gs = groups(found, planned)
    failed = [r for r in found if (r.get("job") or {}).get("status") != "ok"]
    lines = [f"# Campaign of {campaign.get('spec')}", ""]
    missing = len(planned) - len(found)
    lines.append(
        f"{len(planned)} jobs: {len(found) - len(failed)} ok, {len(failed)} failed"
        + (f", {missing} not run yet" if missing else "")
        + f"; {sum(float(r.get('sim_time_s') or 0) for r in found):.1f} s simulated in "
        f"{sum(float(r.get('wall_time_s') or 0) for r in found):.1f} s of runs."
    )
    variants = campaign.get("variants") or {}
    if any(v.get("overrides") for v in variants.values()):
        lines += ["", "## Variants", ""]
        lines += _table(
            ["variant", "overrides"],
            (
                [f"`{label}`", ", ".join(f"`{p}={_value(x)}`" for p, x in v["overrides"].items())]
                for label, v in variants.items()
            ),
        )
    if any(is_cell(r) for r in found):
        lines += ["", "## Red cubes binned", ""] + _cell_table(gs)
    else:
        lines += _plant_tables(gs)
    lines += ["", "## Compute time per step", ""] + _compute_table(gs)
    if failed:
        lines += ["", "## Failures", ""] + _failures(failed)
    return "\n".join(lines) + "\n"


def _cell_table(gs: Sequence[Group]) -> list[str]:
    body = []
    for g in gs:
        k, n, rate, lo, hi = g.binned()
        errors = g.grasp_errors()
        rtf = [float(r["real_time_factor"]) for r in g.ok if r.get("real_time_factor")]
        body.append(
            [
                g.scenario,
                f"`{g.variant}`",
                f"{len(g.reports)}/{g.planned}",
                len(g.failed),
                f"{k}/{n}",
                _pct(rate),
                f"{_pct(lo)} – {_pct(hi)}" if n else "–",
                f"{g.count('non_targets_binned')}/{g.count('non_targets_spawned')}",
                _num(statistics.median(errors)) if errors else "–",
                _num(statistics.median(rtf)) if rtf else "–",
            ]
        )
    return _table(
        [
            "scenario",
            "variant",
            "jobs",
            "failed",
            "red binned",
            "rate",
            "95 % CI",
            "others binned",
            "median grasp error (mm)",
            "median real-time factor",
        ],
        body,
    )


def figure_keys(gs: Sequence[Group]) -> tuple[list[str], dict[str, float]]:
    """The plant figures that vary between the successful jobs, and those that do not
    (with their one value)."""
    values: OrderedDict[str, list[float]] = OrderedDict()
    for g in gs:
        for r in g.ok:
            for k, v in plant_figures(r).items():
                values.setdefault(k, []).append(v)
    varying = [k for k, vs in values.items() if len(set(vs)) > 1]
    constant = {k: vs[0] for k, vs in values.items() if len(set(vs)) == 1}
    return varying, constant


def _spread(values: Sequence[float]) -> str:
    if not values:
        return "–"
    if min(values) == max(values):
        return _num(values[0], 4)
    mean = statistics.fmean(values)
    return f"{_num(mean, 4)} ({_num(min(values), 4)} – {_num(max(values), 4)})"


def _plant_tables(gs: Sequence[Group]) -> list[str]:
    varying, constant = figure_keys(gs)
    lines = ["", "## Plant figures", ""]
    if not varying and not constant:
        return lines + ["The plant's reports carry no numeric figures."]
    if varying:
        lines.append("Mean over the successful jobs (min – max).")
        many = len({g.scenario for g in gs}) > 1
        names = [f"{g.scenario} · `{g.variant}`" if many else f"`{g.variant}`" for g in gs]
        for start in range(0, len(gs), 5):
            chunk = gs[start : start + 5]
            body = [
                [
                    k,
                    *(
                        _spread([v for r in g.ok if (v := plant_figures(r).get(k)) is not None])
                        for g in chunk
                    ),
                ]
                for k in varying
            ]
            lines += ["", *_table(["figure", *names[start : start + 5]], body)]
        lines += [
            "",
            "Jobs: "
            + ", ".join(
                f"{name} {len(g.reports)}/{g.planned}"
                + (f" ({len(g.failed)} failed)" if g.failed else "")
                for name, g in zip(names, gs, strict=True)
            )
            + ".",
        ]
    if constant:
        lines += [
            "",
            "The same in every job: "
            + ", ".join(f"{k} = {_num(v, 6)}" for k, v in constant.items())
            + ".",
        ]
    return lines


def _compute_table(gs: Sequence[Group]) -> list[str]:
    body = []
    for g in gs:
        subs = sorted({s for r in g.ok for s in (r.get("subsystems") or {})})
        for s in subs:
            timing = [r["subsystems"][s] for r in g.ok if s in (r.get("subsystems") or {})]
            p99 = [float(t["compute_ms"]["p99"]) for t in timing]
            period = timing[0].get("period_ms")
            body.append(
                [
                    g.scenario,
                    f"`{g.variant}`",
                    s,
                    period,
                    _num(statistics.median(p99)),
                    _num(max(p99)),
                    sum(int(t.get("overruns") or 0) for t in timing),
                ]
            )
    if not body:
        return ["No successful job."]
    return _table(
        [
            "scenario",
            "variant",
            "subsystem",
            "period (ms)",
            "p99 (ms), median job",
            "p99 (ms), worst job",
            "overruns",
        ],
        body,
    )


def _failures(failed: Sequence[dict[str, Any]]) -> list[str]:
    causes: OrderedDict[tuple[str, str], list[str]] = OrderedDict()
    for r in failed:
        job = r.get("job") or {}
        message = str(job.get("message") or r.get("message") or "").strip()
        first = message.splitlines()[0] if message else "(no message)"
        causes.setdefault((outcome_of(r), first), []).append(str(job.get("key")))
    body = []
    for (kind, message), keys in causes.items():
        shown = ", ".join(f"`{k}`" for k in keys[:8]) + (
            f" and {len(keys) - 8} more" if len(keys) > 8 else ""
        )
        body.append([kind, len(keys), message[:300], shown])
    return _table(["cause", "jobs", "message", "jobs"], body)


# -- the folder's summary -------------------------------------------------------------------------
@dataclass
class Summary:
    markdown: str
    csv: str
    reports: list[dict[str, Any]]
    planned: list[dict[str, Any]]
    campaign: dict[str, Any]


def summarise(store: Store) -> Summary | None:
    """The folder's summary from its campaign file and reports; None when it holds no
    campaign."""
    campaign = store.campaign()
    planned = campaign_jobs(store)
    if campaign is None or planned is None:
        return None
    found = reports(store, planned)
    columns = [str(c) for c in campaign.get("columns") or []]
    return Summary(
        to_markdown(found, planned, campaign),
        to_csv(rows(found, columns)),
        found,
        planned,
        campaign,
    )


def write_summary(store: Store, summary: Summary) -> list[str]:
    write_atomic(store.root / "summary.csv", summary.csv)
    write_atomic(store.root / "summary.md", summary.markdown)
    return [str(store.root / "summary.csv"), str(store.root / "summary.md")]
