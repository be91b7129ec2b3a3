"""The long run documented in docs/architecture.md runs as shown (for 6 seconds here)."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys

from tests.conftest import ROOT

DOC = ROOT / "docs" / "architecture.md"


def test_the_documented_long_run_counts_its_mutants(tmp_path) -> None:
    blocks = re.findall(r"```sh\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    (command,) = [
        line.strip() for b in blocks for line in b.splitlines() if "benchmarks/fuzz.py" in line
    ]
    argv = shlex.split(command)
    assert argv[:2] == ["python", "benchmarks/fuzz.py"] and "--minutes" in argv
    argv[argv.index("--minutes") + 1] = "0.1"
    argv = [sys.executable, str(ROOT / argv[1]), *argv[2:], "--out", str(tmp_path / "failures")]
    done = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    output = done.stdout + done.stderr
    assert "Traceback" not in output, output
    assert done.returncode in (0, 1), output  # 1: failures found, each with its reproducer
    counts = re.search(r"^mutants: (\d+) in ", done.stdout, re.M)
    assert counts and int(counts[1]) > 0, output
    for outcome in ("valid", "located diagnostics", "failures"):
        assert re.search(rf"^  {outcome}: \d+", done.stdout, re.M), output
    if done.returncode == 1:
        assert any((tmp_path / "failures").iterdir()), output
