"""Golden files: the exact DOT, Mermaid, Markdown and LaTeX of the traffic-light example.

The output is deterministic (insertion order everywhere), so a change in a golden diff is
a change in what users get. After an intended change, regenerate the goldens with

    REDCUBE_UPDATE_GOLDEN=1 python -m pytest tests/export/test_golden.py

and review the diff of tests/export/golden/ before committing it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from redcube.export.diagrams import diagrams, render_text
from redcube.export.docs import render

GOLDEN = Path(__file__).resolve().parent / "golden" / "traffic_light"
UPDATE = os.environ.get("REDCUBE_UPDATE_GOLDEN") == "1"
DIAGRAMS = ["structure", "fsm_controller", "fsm_button", "fsm_lamps", "dfd_controller_Rest",
            "dfd_controller_Start", "dfd_controller_Cycle", "dfd_button_Sense", "dfd_lamps_Hold",
            "dfd_lamps_Switch"]


def compare(name: str, text: str) -> None:
    path = GOLDEN / name
    if UPDATE:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return
    assert path.is_file(), f"no golden {path.name}; run with REDCUBE_UPDATE_GOLDEN=1"
    assert text == path.read_text(encoding="utf-8"), f"{name} differs from its golden"


def test_diagram_names_are_stable(traffic) -> None:
    assert [d.name for d in diagrams(traffic.system)] == DIAGRAMS


@pytest.mark.parametrize("fmt", ["dot", "mermaid"])
@pytest.mark.parametrize("name", DIAGRAMS)
def test_diagram_golden(traffic, name: str, fmt: str) -> None:
    diagram = {d.name: d for d in diagrams(traffic.system)}[name]
    compare(f"{name}.{'dot' if fmt == 'dot' else 'mmd'}", render_text(diagram, fmt))


@pytest.mark.parametrize(("fmt", "suffix"), [("md", "md"), ("latex", "tex")])
def test_description_golden(traffic, fmt: str, suffix: str) -> None:
    text = render(traffic.system, traffic.diagnostics, fmt, source="traffic_light.yaml",
                  figures_dir="traffic_light_figures")
    compare(f"traffic_light.{suffix}", text)
