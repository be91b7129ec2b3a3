"""`redcube run --rerun FILE.rrd`: the recording of the shared short run reads back with the
Rerun SDK — its entities, its timeline, the behaviours — and bad requests are refused before
anything runs. Skipped, saying why, when the rerun extra is not installed."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import pytest
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.view import rerun_log
from tests.conftest import SPECS

needs_rerun = pytest.mark.skipif(
    not rerun_log.rerun_available(),
    reason="the rerun extra is not installed: pip install -e '.[rerun]'",
)


def _read(path: Path) -> dict[str, dict]:
    """entity -> rows, first and last sim_time (s), and the columns' values by name."""
    from rerun.chunk import RrdReader

    out: dict[str, dict] = defaultdict(lambda: {"rows": 0, "t": [], "values": defaultdict(list)})
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        entry = out[chunk.entity_path]
        entry["rows"] += chunk.num_rows
        names = batch.schema.names
        if "sim_time" in names:
            entry["t"] += [
                t.total_seconds() for t in batch.column("sim_time").to_pylist() if t is not None
            ]
        for name in names:
            if ":" in name:
                entry["values"][name] += batch.column(name).to_pylist()
    return out


@needs_rerun
def test_the_recording_reads_back_with_its_entities_and_time_range(a1_run) -> None:
    assert a1_run.rerun is not None and a1_run.rerun.stat().st_size > 100_000
    assert f"Rerun recording {a1_run.rerun}" in a1_run.output
    data = _read(a1_run.rerun)
    for entity in (
        "/world/tcp",
        "/world/camera",
        "/world/camera/image",
        "/world/camera/r1_1.y_c.T_CG_c",
        "/world/camera/image/r1_1.y_c.T_CG_c",
        "/world/belt",
        "/world/container",
        "/behaviours/c1",
        "/behaviours/e1_1",
        "/behaviours/r1_1",
        "/fields/c1/memory/track_p",
        "/fields/c1/memory/STATUS",
        "/fields/c1/x_e/T_0E_c/z",
        "/fields/c1/x_e/w_c",
        "/fields/c1/y_e/w_e",
    ):
        assert entity in data, sorted(data)
    cubes = [e for e in data if e.startswith("/world/cubes/")]
    assert cubes, "the cubes are in the 3-D scene"
    # the camera's 150 images, one per 40 ms, and its pinhole
    images = data["/world/camera/image"]
    assert len([v for v in images["values"]["EncodedImage:blob"] if v]) == 150
    assert min(images["t"]) == 0.0 and max(images["t"]) == pytest.approx(5.96)
    # the tool centre point every 40 ms over the whole run
    tcp = data["/world/tcp"]
    assert min(tcp["t"]) == 0.0 and max(tcp["t"]) == pytest.approx(5.96)
    # c1's behaviours as state changes: Idle, then Pick, Place, Idle again
    states = [s for s in data["/behaviours/c1"]["values"]["StateChange:state"] if s]
    assert [s[0] for s in states][:4] == ["Idle", "Pick", "Place", "Idle"]
    # track_p: one sample per c1 step, three components
    track = data["/fields/c1/memory/track_p"]
    assert len(track["t"]) == 600
    assert all(len(v) == 3 for v in track["values"]["Scalars:scalars"] if v is not None)


@needs_rerun
def test_the_detected_cube_is_recorded_where_the_camera_saw_it(a1_run) -> None:
    data = _read(a1_run.rerun)
    boxes = data["/world/camera/r1_1.y_c.T_CG_c"]["values"]
    translations = [t[0] for t in boxes["Transform3D:translation"] if t]
    assert translations, "r1_1 reported the cube"
    depths = [t[2] for t in translations]
    # the camera is 0.55 m above the floor, the belt's top 0.10 m: a cube's top about 0.41 m
    assert all(0.35 < z < 0.46 for z in depths), depths
    sizes = [h[0][0] * 2 for h in boxes["Boxes3D:half_sizes"] if h]
    assert all(0.03 < s < 0.06 for s in sizes), sizes  # the short scenario's cubes


@needs_rerun
@pytest.mark.parametrize(
    ("field", "expected"),
    [("c1.memory.trak_p", "did you mean 'track_p'?"), ("c1.x_e", "is not a field path")],
)
def test_bad_recording_fields_are_refused_before_running(
    tmp_path: Path, field: str, expected: str
) -> None:
    out = tmp_path / "bad.rrd"
    result = CliRunner().invoke(
        app,
        ["run", str(SPECS / "agent_a1.yaml"), "--rerun", str(out), "--rerun-field", field],
    )
    assert result.exit_code == 1 and expected in result.output, result.output
    assert "nothing was run" in result.output and not out.exists()


@needs_rerun
def test_named_fields_of_a_spec_without_a_plant(tmp_path: Path) -> None:
    out = tmp_path / "counter.rrd"
    result = CliRunner().invoke(
        app,
        [
            "run",
            str(SPECS / "examples" / "counter.yaml"),
            "--duration",
            "2",
            "--rerun",
            str(out),
            "--rerun-field",
            "c.memory.seen",
            "--rerun-field",
            "c.memory.phase",
            "--quiet",
        ],
    )
    assert result.exit_code == 0, result.output
    data = _read(out)
    assert len(data["/fields/c/memory/seen"]["t"]) == 20  # every step of c
    phases = {s[0] for s in data["/fields/c/memory/phase"]["values"]["StateChange:state"] if s}
    assert phases == {"COUNTING", "HOLD"}
    assert "/behaviours/ticker" in data and not any(
        e.startswith("/world/") for e in data if e != "/world"
    )


def test_without_the_extra_rerun_is_refused_saying_how_to_install(
    tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.setattr(rerun_log, "rerun_available", lambda: False)
    out = tmp_path / "x.rrd"
    result = CliRunner().invoke(
        app, ["run", str(SPECS / "examples" / "counter.yaml"), "--rerun", str(out)]
    )
    assert result.exit_code == 1, result.output
    assert "pip install 'redcube[rerun]'" in result.output and not out.exists()
