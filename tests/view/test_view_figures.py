"""The user guide's pictures of a run: docs/figures/refresh.py makes them from the shared
run (the same `redcube run` arguments), and the committed ones are what it makes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tests.conftest import ROOT
from tests.view.conftest import REFRESH

FIGURES = ROOT / "docs" / "figures"


def test_the_refresh_script_makes_both_pictures(a1_run, tmp_path: Path) -> None:
    import imageio.v2 as imageio

    plot, still = REFRESH.figures(a1_run.trace, a1_run.video, tmp_path)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    frame = imageio.imread(still)
    video = imageio.get_reader(str(a1_run.video))
    assert frame.shape[:2] == video.get_meta_data()["size"][::-1]
    committed = imageio.imread(FIGURES / "video_frame.png")
    assert committed.shape == frame.shape
    # the committed still is this frame (up to the encoder's rounding)
    assert np.abs(committed.astype(int) - frame.astype(int)).mean() < 4.0


def test_the_guide_shows_the_pictures() -> None:
    guide = (ROOT / "docs" / "user-guide.md").read_text(encoding="utf-8")
    for name in ("trace_plot.png", "video_frame.png"):
        assert f"(figures/{name})" in guide and (FIGURES / name).is_file()
    assert "python docs/figures/refresh.py" in guide


def test_the_guides_trace_summary_is_the_shared_runs(a1_run) -> None:
    import re

    from typer.testing import CliRunner

    from redcube.cli.main import app

    guide = (ROOT / "docs" / "user-guide.md").read_text(encoding="utf-8")
    section = guide[guide.index("### `trace summary`") :]
    shown = re.search(r"```\n(.*?)```", section, re.S).group(1).splitlines()
    result = CliRunner().invoke(app, ["trace", "summary", str(a1_run.trace)])
    assert result.exit_code == 0
    assert shown == result.stdout.splitlines()[2:]
