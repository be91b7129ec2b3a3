"""`redcube check SPEC`: safety properties of the whole system, with counterexample runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from redcube.cli.common import EXIT_INVALID, EXIT_OK, err, out, print_diagnostics
from redcube.errors import Diagnostic, Location


def check(
    spec: Annotated[Path, typer.Argument(help="The spec to check.")],
    never: Annotated[
        list[str] | None,
        typer.Option("--never", metavar="CONDITION", help="A condition no run may reach."),
    ] = None,
    always: Annotated[
        list[str] | None,
        typer.Option("--always", metavar="CONDITION", help="A condition every state keeps."),
    ] = None,
    steps: Annotated[
        int, typer.Option("--steps", min=1, max=100_000, help="Steps to unroll at most.")
    ] = 40,
    timeout: Annotated[
        float,
        typer.Option(
            "--proof-timeout", min=0.01, max=3600, metavar="SECONDS", help="Time per property."
        ),
    ] = 30.0,
    counterexample: Annotated[
        Path | None,
        typer.Option(
            "--counterexample",
            metavar="FILE",
            help="Write a violated property's run here, as a scripted-plant scenario.",
        ),
    ] = None,
) -> None:
    """Decide safety properties: the spec's `properties:` and those given with --never and
    --always. Each holds for every run, holds up to K steps, or is violated (with the
    shortest run that violates it); exit 1 when one is violated."""
    from redcube.check.engine import check_property, table
    from redcube.check.model import SystemModel
    from redcube.check.props import Property, parse_property
    from redcube.check.scenario import write_scenario
    from redcube.expr.parse import ExprError
    from redcube.spec.load import check_spec

    result = check_spec(spec)
    if not result.ok or result.system is None:
        print_diagnostics(result.diagnostics)
        err.print(f"{spec}: invalid spec, nothing was checked", markup=False)
        raise typer.Exit(EXIT_INVALID)
    system = result.system
    props: list[Property] = []
    problems: list[Diagnostic] = []
    given = [("never", t) for t in never or []] + [("always", t) for t in always or []]
    for i, (kind, text) in enumerate(given, 1):
        try:
            props.append(Property(f"--{kind} #{i}", kind, text, parse_property(text, system)))
        except ExprError as exc:
            problems.append(
                Diagnostic(Location(f"--{kind}", 1, exc.col + 1), exc.message, hint=exc.hint)
            )
    if not given:
        for p in system.properties:
            props.append(
                Property(p.name, p.kind, p.text, parse_property(p.text, system), p.meaning)
            )
    model = SystemModel(system)
    problems += model.problems
    if problems:
        print_diagnostics(problems)
        err.print(f"{spec}: nothing was checked", markup=False)
        raise typer.Exit(EXIT_INVALID)
    if not props:
        err.print(
            f"{spec}: no property to check: give --never CONDITION or --always CONDITION, "
            "or add a properties: section to the spec",
            markup=False,
        )
        raise typer.Exit(EXIT_INVALID)
    code = EXIT_OK
    subs = [s.key for s in model.subs]
    for prop in props:
        verdict = check_property(model, prop, steps, timeout)
        out.print(f"{prop.name}: {prop.statement}: {verdict.text}", markup=False)
        cex = verdict.counterexample
        if cex is None:
            continue
        code = EXIT_INVALID
        rows = table(cex, subs)
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        for row in rows:
            out.print(
                "  " + "  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)), markup=False
            )
        if counterexample is not None:
            path = counterexample
            if len(props) > 1:
                tag = "".join(c if c.isalnum() else "_" for c in prop.name).strip("_")
                path = counterexample.with_name(f"{counterexample.stem}_{tag}.yaml")
            write_scenario(cex, path, prop, str(spec))
            out.print(
                f"  counterexample written to {path}; replay it with: "
                f"redcube run {spec} --scenario {path}",
                markup=False,
            )
    raise typer.Exit(code)
