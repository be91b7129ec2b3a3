"""'did you mean' is written in one place (redcube.errors.did_you_mean) and says the same
wherever a name is unknown: in a spec's keys, a condition, a property or a binding."""

from __future__ import annotations

from pathlib import Path

from redcube.errors import did_you_mean

PACKAGE = Path(__file__).resolve().parents[2] / "redcube"


def test_did_you_mean() -> None:
    assert did_you_mean("STATSU", ["STATUS", "w_p"]) == "did you mean 'STATUS'?"
    assert did_you_mean("zzz", ["STATUS", "w_p"]) is None
    assert did_you_mean("pose_eror", ["pose_error"], prefix="m:") == "did you mean 'm:pose_error'?"


def test_close_names_are_found_in_one_place_only() -> None:
    users = sorted(str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                   if "get_close_matches" in p.read_text(encoding="utf-8"))
    assert users == ["errors.py"]
