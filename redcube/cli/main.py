"""The `redcube` command: joins the sub-apps; holds no logic of its own."""

from __future__ import annotations

import typer

from redcube import __version__
from redcube.cli import check as check_cmd
from redcube.cli import diagram as diagram_cmd
from redcube.cli import docs_cmd as docs_command
from redcube.cli import run as run_cmd
from redcube.cli import sweep as sweep_cmd
from redcube.cli import trace_cmd
from redcube.cli import validate as validate_cmd
from redcube.cli.common import guarded

app = typer.Typer(
    name="redcube",
    help="Design, check, draw, document and run embodied-agent control systems.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"redcube {__version__}")
        raise typer.Exit(0)


@app.callback()
def main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """redcube: embodied-agent control systems, checked, drawn, documented and running."""


app.command("validate")(guarded(validate_cmd.validate))
app.command("check")(guarded(check_cmd.check))
app.command("schema")(guarded(validate_cmd.schema))
app.command("run")(guarded(run_cmd.run))
app.add_typer(trace_cmd.app, name="trace")
app.command("diagram")(guarded(diagram_cmd.diagram))
app.command("docs")(guarded(docs_command.docs))
app.add_typer(sweep_cmd.app, name="sweep")
