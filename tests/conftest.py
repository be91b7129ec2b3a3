"""Shared fixtures: paths of the repository's specs and a runner for the CLI."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()
