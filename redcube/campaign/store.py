"""A campaign's folder: where every file goes, written so that nothing half-written is read.

    DIR/campaign.json          the plan: spec, scenarios, seeds, overrides, every job's key
    DIR/jobs/SCENARIO/VARIANT/seed-N.json   each job's report, with its `job` section
    DIR/variants/VARIANT.json  the variant's overrides and derived figures
    DIR/variants/VARIANT.md    its formal description (figures in VARIANT_figures/)
    DIR/summary.csv, DIR/summary.md, DIR/plots/   the aggregation
    DIR/logs/worker-N.log      what the local workers printed (a crash's last words)

Every file is written to a temporary name in its folder and renamed into place, so a
report is either whole or absent, whatever kills the campaign. One campaign at a time
writes to a folder (a lock file says which process).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from redcube.errors import Diagnostic, Location, SpecError

CAMPAIGN = "campaign.json"
FILE_MODE = 0o644
LOCK = ".lock"


def write_atomic(path: Path, content: str | bytes) -> None:
    """Write `content` to `path` through a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    data = content.encode("utf-8") if isinstance(content, str) else content
    try:
        os.fchmod(fd, FILE_MODE)  # mkstemp makes files only their owner can read
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_json(path: Path, data: Any) -> None:
    write_atomic(path, json.dumps(data, indent=2, default=str) + "\n")


def read_json(path: Path) -> Any | None:
    """The JSON at `path`, or None when it is missing or unreadable."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


@dataclass(frozen=True)
class Store:
    root: Path

    @property
    def jobs(self) -> Path:
        return self.root / "jobs"

    @property
    def variants(self) -> Path:
        return self.root / "variants"

    @property
    def plots(self) -> Path:
        return self.root / "plots"

    @property
    def logs(self) -> Path:
        return self.root / "logs"

    def report_path(self, key: str) -> Path:
        return self.jobs / f"{key}.json"

    def read_report(self, key: str) -> dict[str, Any] | None:
        data = read_json(self.report_path(key))
        return data if isinstance(data, dict) else None

    def write_report(self, key: str, report: dict[str, Any]) -> None:
        write_json(self.report_path(key), report)

    def campaign(self) -> dict[str, Any] | None:
        data = read_json(self.root / CAMPAIGN)
        return data if isinstance(data, dict) else None


def prepare(root: Path) -> Store:
    """Make the folder (and its parents) and check that it can be written; SpecError
    located at `--out` otherwise."""
    where = Location(f"--out {root}")
    try:
        if root.exists() and not root.is_dir():
            raise SpecError([Diagnostic(where, "--out names a file, not a folder")])
        root.mkdir(parents=True, exist_ok=True)
        probe = root / ".write-test"
        probe.write_text("", encoding="utf-8")
        probe.unlink()
    except OSError as exc:
        raise SpecError(
            [Diagnostic(where, f"cannot write the campaign folder: {exc.strerror or exc}")]
        ) from None
    return Store(root)


@contextlib.contextmanager
def locked(store: Store) -> Iterator[None]:
    """Hold the folder's lock while a campaign writes to it; SpecError when another
    process holds it."""
    path = store.root / LOCK
    f = open(path, "a+", encoding="utf-8")  # noqa: SIM115 (held for the whole block)
    try:
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.seek(0)
            who = f.read().strip() or "another process"
            raise SpecError(
                [
                    Diagnostic(
                        Location(f"--out {store.root}"),
                        f"another campaign is writing to this folder ({who})",
                        hint="wait for it to end, or give another --out",
                    )
                ]
            ) from None
        f.seek(0)
        f.truncate()
        f.write(f"pid {os.getpid()}\n")
        f.flush()
        yield
    finally:
        f.close()
