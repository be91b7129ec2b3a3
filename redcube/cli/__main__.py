"""`python -m redcube.cli`: the same as the `redcube` command."""

from redcube.cli.main import app

app(prog_name="redcube")
