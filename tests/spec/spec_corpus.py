"""Reading the expectations written at the top of each corpus spec.

Each file under `bad/` and `warn/` starts with one or more lines

    # expect: LINE:COL: SEVERITY: MESSAGE-SUBSTRING [| hint: HINT-SUBSTRING]

naming a diagnostic that `check_spec` must report at exactly that place. Errors that are
not listed fail the test too, so a mistake gives one message, not a cascade.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
BAD = HERE / "bad"
WARN = HERE / "warn"
GOOD = HERE / "good"

_EXPECT = re.compile(
    r"^# expect: (?:(?P<line>\d+):(?P<col>\d+): )?(?P<severity>error|warning): "
    r"(?P<message>.+?)(?: \| hint: (?P<hint>.+))?$"
)


@dataclass(frozen=True)
class Expect:
    line: int
    col: int
    severity: str
    message: str
    hint: str | None

    def __str__(self) -> str:
        return f"{self.line}:{self.col}: {self.severity}: {self.message}"


def expectations(path: Path) -> list[Expect]:
    """The `# expect:` lines at the top of `path` (the file may be binary after them)."""
    out = []
    for raw in path.read_bytes().split(b"\n"):
        line = raw.decode("utf-8", errors="replace").rstrip("\r")
        match = _EXPECT.match(line)
        if not match:
            break
        out.append(
            Expect(
                int(match["line"] or 0),
                int(match["col"] or 0),
                match["severity"],
                match["message"],
                match["hint"],
            )
        )
    return out


def corpus(folder: Path) -> list[Path]:
    return sorted(folder.glob("*.yaml"))
