"""Shared fixtures and scenario builders for the plant tests."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

from redcube.plant import CellConfig, ConveyorCell, Scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture
def make_cell():
    """Build cells that are closed at the end of the test."""
    cells: list[ConveyorCell] = []

    def build(scenario: Scenario | None = None, config: CellConfig | None = None, **kw: Any):
        cell = ConveyorCell(config or CellConfig(), scenario or Scenario(), **kw)
        cells.append(cell)
        return cell

    yield build
    for cell in cells:
        cell.close()
