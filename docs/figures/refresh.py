"""Refresh the user guide's pictures of a run: `python docs/figures/refresh.py`.

Runs the reference agent on the short scenario for 6 simulated seconds with a trace and a
video — the very run tests/view/ share — then writes, beside this script,
`trace_plot.png` (`redcube trace plot`'s default set) and `video_frame.png` (the video's
frame at STILL_S, while c1 picks the cube r1,1 has just reported). Takes about half a
minute.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
RUN_ARGS = ["--scenario", "scenarios/short.yaml", "--duration", "6"]
"""Options of the run (the scenario relative to specs/)."""
STILL_S = 2.28


def run_args(specs: Path, trace: Path, video: Path) -> list[str]:
    """`redcube run`'s arguments for the figures' run."""
    scenario = str(specs / RUN_ARGS[1])
    return [
        "run",
        str(specs / "agent_a1.yaml"),
        "--scenario",
        scenario,
        *RUN_ARGS[2:],
        "--trace",
        str(trace),
        "--video",
        str(video),
    ]


def figures(trace: Path, video: Path, out: Path) -> list[Path]:
    """The plot of the trace and the still of the video, written into `out`."""
    import imageio.v2 as imageio
    from typer.testing import CliRunner

    from redcube.cli.main import app

    plot = out / "trace_plot.png"
    result = CliRunner().invoke(app, ["trace", "plot", str(trace), "--out", str(plot)])
    if result.exit_code != 0:
        raise RuntimeError(result.output)
    still = out / "video_frame.png"
    reader = imageio.get_reader(str(video))
    try:
        frame = reader.get_data(round(STILL_S * reader.get_meta_data()["fps"]))
    finally:
        reader.close()
    imageio.imwrite(str(still), frame)
    return [plot, still]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE, help="folder for the pictures")
    args = parser.parse_args(argv)
    from typer.testing import CliRunner

    from redcube.cli.main import app

    with tempfile.TemporaryDirectory() as scratch:
        trace, video = Path(scratch) / "trace.jsonl", Path(scratch) / "run.mp4"
        result = CliRunner().invoke(app, [*run_args(ROOT / "specs", trace, video), "--quiet"])
        if result.exit_code != 0:
            print(result.output, file=sys.stderr)
            return 1
        for path in figures(trace, video, args.out):
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
