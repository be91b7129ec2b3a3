"""Fixtures of the export tests: the checked example and reference specs, read once."""

from __future__ import annotations

from pathlib import Path

import pytest

from redcube.spec.load import CheckResult, check_spec

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
TRAFFIC_LIGHT = SPECS / "examples" / "traffic_light.yaml"
AGENT_A1 = SPECS / "agent_a1.yaml"


@pytest.fixture(scope="session")
def traffic() -> CheckResult:
    result = check_spec(TRAFFIC_LIGHT)
    assert result.ok, "\n".join(d.render(False) for d in result.diagnostics)
    return result


@pytest.fixture(scope="session")
def a1() -> CheckResult:
    result = check_spec(AGENT_A1)
    assert result.system is not None
    return result
