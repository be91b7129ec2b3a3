"""Which diagrams a System has, what their files are called, and writing them.

File names (one file per view and subsystem/behaviour, the extension by format):
- `structure.<ext>`: the whole system;
- `system.<ext>`: the agents and their links, when the system has several agents;
- `fsm_<subsystem>.<ext>`: one per subsystem;
- `dfd_<subsystem>_<behaviour>.<ext>`: one per behaviour that has transition functions.

A subsystem is named by its key (`ir.Subsystem.key`): `c` in a system of one agent,
`a1.c` in one of several, so that two agents' subsystems `c` get files of their own.

A name longer than MAX_STEM characters (names may be as long as one likes; a file name has
at most 255 bytes) is cut, with a hash of the whole name after it, so that each diagram
still has a file of its own.

`dot` and `mermaid` are plain text and always written. `svg`, `png` (and `pdf`, which the
LaTeX description uses) are rendered from the DOT text by Graphviz's `dot` program when it
is installed; when it is not, the DOT files are written instead and the result says why.
"""

from __future__ import annotations

import hashlib
import shutil
import subprocess
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from redcube.errors import RedcubeError
from redcube.export.dfd import dfd_graph
from redcube.export.dot import to_dot
from redcube.export.graph import Graph
from redcube.export.mermaid import to_mermaid
from redcube.export.views import fsm_graph, structure_graph, system_graph
from redcube.spec import ir

VIEWS = ("structure", "system", "fsm", "dfd")
MAX_STEM = 120
"""The longest file name stem of a diagram (longer names are cut and hashed)."""
TEXT_FORMATS = {"dot": ".dot", "mermaid": ".mmd"}
RENDERED_FORMATS = {"svg": ".svg", "png": ".png", "pdf": ".pdf"}
DOT_TIMEOUT_S = 60
DOT_BATCH = 64
"""DOT files rendered by one run of `dot` (a run per file cost a spec of 300 agents over a
minute, nearly all of it starting `dot`)."""


class ExportError(RedcubeError):
    """A diagram could not be written or rendered (unwritable folder, `dot` refused it)."""


@dataclass(frozen=True)
class Diagram:
    """One drawn view: `name` is the file stem."""

    view: str
    name: str
    graph: Graph
    subsystem: str | None = None
    behaviour: str | None = None

    @property
    def stem(self) -> str:
        """The stem of the diagram's files: its name, cut and hashed when too long."""
        if len(self.name) <= MAX_STEM:
            return self.name
        digest = hashlib.sha256(self.name.encode("utf-8")).hexdigest()[:12]
        return f"{self.name[: MAX_STEM - len(digest) - 1]}_{digest}"


@dataclass
class WriteResult:
    paths: list[Path] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def diagrams(system: ir.System, views: Iterable[str] = VIEWS) -> list[Diagram]:
    """Every diagram of the requested views, in a fixed order: structure, system (only
    with several agents), FSMs, DFDs."""
    wanted = set(views)
    out: list[Diagram] = []
    if "structure" in wanted:
        out.append(Diagram("structure", "structure", structure_graph(system)))
    if "system" in wanted and len(system.agents) > 1:
        out.append(Diagram("system", "system", system_graph(system)))
    subs = system.subsystems()
    if "fsm" in wanted:
        out += [Diagram("fsm", f"fsm_{s.key}", fsm_graph(s), s.key) for s in subs]
    if "dfd" in wanted:
        for s in subs:
            for b in s.behaviours.values():
                if b.transitions:
                    g = dfd_graph(s, b)
                    out.append(Diagram("dfd", g.name, g, s.key, b.name))
    return out


def render_text(diagram: Diagram, fmt: str) -> str:
    """The diagram as DOT or Mermaid text."""
    if fmt == "dot":
        return to_dot(diagram.graph)
    if fmt == "mermaid":
        return to_mermaid(diagram.graph)
    raise ValueError(f"not a text format: {fmt!r}")


def dot_program() -> str | None:
    """The path of Graphviz's `dot`, or None when it is not installed."""
    return shutil.which("dot")


def _write(path: Path, text: str) -> Path:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from exc
    return path


def prepare_folder(folder: Path) -> None:
    """Create `folder` (and parents); ExportError when that is impossible."""
    if folder.exists() and not folder.is_dir():
        raise ExportError(f"the output path {folder} is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        reason = exc.strerror or exc
        raise ExportError(f"cannot create the output folder {folder}: {reason}") from exc


def render_with_dot(dot_file: Path, fmt: str, program: str) -> Path:
    """Run `dot -T<fmt>` on a written DOT file; the output lies beside it."""
    target = dot_file.with_suffix(RENDERED_FORMATS[fmt])
    try:
        run = subprocess.run([program, f"-T{fmt}", str(dot_file), "-o", str(target)],
                             capture_output=True, text=True, timeout=DOT_TIMEOUT_S, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ExportError(f"Graphviz could not render {dot_file}: {exc}") from exc
    if run.returncode != 0:
        raise ExportError(f"Graphviz refused {dot_file}: {run.stderr.strip()}")
    return target


def render_all_with_dot(dot_files: list[Path], fmt: str, program: str) -> list[Path]:
    """Run `dot -T<fmt>` on written DOT files, DOT_BATCH files a run; each output lies
    beside its DOT file. When a run fails, its files are rendered one by one, so the error
    names the file Graphviz refused."""
    suffix = RENDERED_FORMATS[fmt]
    out: list[Path] = []
    for start in range(0, len(dot_files), DOT_BATCH):
        batch = dot_files[start : start + DOT_BATCH]
        try:
            run = subprocess.run([program, f"-T{fmt}", "-O", *map(str, batch)],
                                 capture_output=True, text=True, timeout=DOT_TIMEOUT_S,
                                 check=False)
        except subprocess.TimeoutExpired:
            run = None
        except OSError as exc:
            raise ExportError(f"Graphviz could not render {batch[0]}: {exc}") from exc
        if run is None or run.returncode != 0:
            out += [render_with_dot(f, fmt, program) for f in batch]
            continue
        for f in batch:  # -O names the output FILE.dot.svg
            target = f.with_suffix(suffix)
            try:
                f.with_name(f.name + suffix).replace(target)
            except OSError as exc:
                raise ExportError(f"cannot write {target}: {exc.strerror or exc}") from exc
            out.append(target)
    return out


def write_diagrams(items: list[Diagram], folder: Path, fmt: str) -> WriteResult:
    """Write every diagram into `folder` in `fmt`; returns the paths written, in order."""
    if fmt not in TEXT_FORMATS and fmt not in RENDERED_FORMATS:
        raise ValueError(f"unknown format {fmt!r}")
    prepare_folder(folder)
    result = WriteResult()
    if fmt in TEXT_FORMATS:
        for d in items:
            path = folder / f"{d.stem}{TEXT_FORMATS[fmt]}"
            result.paths.append(_write(path, render_text(d, fmt)))
        return result
    program = dot_program()
    if program is None:
        result.warnings.append(
            f"Graphviz's `dot` program is not installed, so no {fmt.upper()} was rendered; "
            "the DOT files were written instead (install Graphviz, e.g. `apt-get install "
            f"graphviz`, then run `dot -T{fmt} FILE.dot -o FILE.{fmt}`)")
    dot_files = [_write(folder / f"{d.stem}.dot", render_text(d, "dot")) for d in items]
    result.paths += render_all_with_dot(dot_files, fmt, program) if program else dot_files
    return result
