"""`python -m redcube`: the same as the `redcube` command (and `python -m redcube.cli`)."""

from redcube.cli.main import app

app(prog_name="redcube")
