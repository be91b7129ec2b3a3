"""Paths the export tests share (a plain module: test files cannot import a conftest safely)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
TRAFFIC_LIGHT = SPECS / "examples" / "traffic_light.yaml"
AGENT_A1 = SPECS / "agent_a1.yaml"
