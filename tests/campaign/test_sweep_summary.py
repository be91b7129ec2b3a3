"""The aggregation: Wilson's interval, a plant's figures, rows of failed jobs."""

from __future__ import annotations

import math

import pytest

from redcube.campaign.summary import plant_figures, rows, to_csv, to_markdown, wilson


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [(8, 10, 0.4902, 0.9433), (0, 10, 0.0, 0.2775), (10, 10, 0.7225, 1.0), (4, 5, 0.3755, 0.9638)],
)
def test_wilson_interval(k, n, lo, hi):
    got = wilson(k, n)
    assert got[0] == pytest.approx(lo, abs=1e-4) and got[1] == pytest.approx(hi, abs=1e-4)


def test_wilson_of_nothing_is_undefined():
    assert all(math.isnan(x) for x in wilson(0, 0))


def test_plant_figures_are_the_numeric_leaves():
    report = {"plant": {"model": "x", "seed": 3, "a": 1, "b": {"c": 2.5, "d": [1, 2]},
                        "e": True, "f": float("nan"), "g": "text"}}  # fmt: skip
    assert plant_figures(report) == {"a": 1, "b.c": 2.5}


def failed(key: str, failure: str, message: str) -> dict:
    return {"outcome": "error", "message": message,
            "job": {"key": key, "scenario": "s", "variant": "v", "seed": 1, "status": "failed",
                    "failure": failure, "message": message, "overrides": {"p": 2}}}  # fmt: skip


def test_failed_jobs_have_rows_and_their_causes_are_grouped():
    found = [failed("s/v/seed-1", "crash", "died"), failed("s/v/seed-2", "crash", "died"),
             failed("s/v/seed-3", "timeout", "too long")]  # fmt: skip
    table = rows(found, ["p"])
    assert [r["outcome"] for r in table] == ["crash", "crash", "timeout"]
    assert table[0]["p"] == "2" and table[0]["message"] == "died"
    assert to_csv(table).splitlines()[0].endswith(",message")
    planned = [{"key": r["job"]["key"], "scenario": "s", "variant": "v"} for r in found]
    md = to_markdown(found, planned, {"spec": "x.yaml", "variants": {}})
    assert "| crash | 2 | died | `s/v/seed-1`, `s/v/seed-2` |" in md
    assert "| timeout | 1 | too long | `s/v/seed-3` |" in md
    assert "3 jobs: 0 ok, 3 failed" in md
