"""docs/campaigns.md runs as written: every `redcube` line of its ```sh blocks, in order, in
a scratch folder holding a copy of specs/ (and docs/, which the image refresh writes to).

The reference agent's campaigns are shortened (2 simulated seconds, at most 2 seeds): the
full ones are the benchmarks'. The command that names a Ray cluster runs against one this
test starts on the loopback address and stops. The page documents every option of the
command, and every image it shows exists.
"""

from __future__ import annotations

import re
import shlex
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from redcube.cli.main import app
from redcube.cli.sweep import app as sweep_app
from tests.conftest import ROOT

DOC = ROOT / "docs" / "campaigns.md"
BLOCK = re.compile(r"```sh\n(.*?)```", re.S)
RAY_PORT = 6391


def commands() -> list[str]:
    text = DOC.read_text(encoding="utf-8")
    return [
        line.strip()
        for block in BLOCK.findall(text)
        for line in block.splitlines()
        if line.strip().startswith("redcube ")
    ]


def shortened(argv: list[str]) -> list[str]:
    """A reference-agent campaign cut to 2 simulated seconds and at most 2 seeds."""
    if argv[:1] != ["sweep"] or "agent_a1" not in argv[1] or "--dry-run" in argv:
        return argv
    out, skip = [], False
    for arg in argv:
        if skip or arg in ("--duration", "--seeds"):
            skip = not skip
            continue
        out.append(arg)
    return [*out, "--duration", "2", "--seeds", "1-2"]


def _listening(port: int) -> bool:
    try:
        socket.create_connection(("127.0.0.1", port), timeout=1).close()
    except OSError:
        return False
    return True


def start_ray(tmp_path: Path) -> subprocess.Popen:
    beside = Path(sys.executable).parent / "ray"
    ray = str(beside) if beside.is_file() else shutil.which("ray")
    if ray is None:
        pytest.fail("the Ray extra is needed: pip install -e '.[ray]'")
    proc = subprocess.Popen(
        [ray, "start", "--head", "--block", "--node-ip-address", "127.0.0.1", "--port",
         str(RAY_PORT), "--num-cpus", "2", "--include-dashboard=false", "--disable-usage-stats"],
        stdout=(tmp_path / "ray.log").open("w"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )  # fmt: skip
    deadline = time.monotonic() + 120
    while not _listening(RAY_PORT):
        if proc.poll() is not None or time.monotonic() > deadline:
            pytest.fail("the Ray head did not start:\n" + (tmp_path / "ray.log").read_text())
        time.sleep(0.5)
    time.sleep(3)  # the raylet registers after the GCS listens
    return proc


def stop(proc: subprocess.Popen) -> None:
    import os
    import signal

    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    try:
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)


def test_the_page_shows_commands():
    cmds = commands()
    assert len(cmds) >= 6 and any("--backend ray" in c for c in cmds)


def test_every_command_of_the_page_runs(tmp_path, monkeypatch):
    pytest.importorskip("ray")
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    (tmp_path / "docs").mkdir()
    monkeypatch.chdir(tmp_path)
    ray_head = None
    try:
        for command in commands():
            argv = shortened(shlex.split(command)[1:])
            if "--address" in argv and ray_head is None:
                ray_head = start_ray(tmp_path)
            result = CliRunner().invoke(app, argv)
            assert result.exit_code == 0, f"{command}\n{result.output}"
            assert "Traceback" not in result.output
    finally:
        if ray_head is not None:
            stop(ray_head)
    assert sorted(p.name for p in (tmp_path / "docs" / "campaigns").glob("*.png"))
    assert (tmp_path / "a1-grid" / "variants" / "gain=0.4,period_ms=20.md").is_file()


def test_every_option_is_documented():
    group = typer.main.get_group(sweep_app)
    text = DOC.read_text(encoding="utf-8")
    for name in ("run", "summary"):
        for param in group.commands[name].params:
            for opt in param.opts:
                if opt.startswith("--") and opt != "--help":
                    assert f"`{opt}" in text or f"[{opt}" in text, opt


def test_every_image_of_the_page_exists():
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", DOC.read_text(encoding="utf-8"))
    assert len(images) == 6
    for image in images:
        path = DOC.parent / image
        assert path.is_file() and path.stat().st_size > 10_000, image
