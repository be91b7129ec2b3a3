"""Fixtures of the export tests: the checked example and reference specs, read once."""

from __future__ import annotations

import pytest
from export_paths import AGENT_A1, TRAFFIC_LIGHT

from redcube.spec.load import CheckResult, check_spec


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
