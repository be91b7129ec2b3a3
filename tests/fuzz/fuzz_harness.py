"""Running a mutant and judging what redcube did with it.

A mutant is written into a fresh workspace that holds what the shipped specs need beside
them (the example blocks and plant, every scenario, a CSV file, a template file) and a few
traps: `trap.py`, a block and plant module whose import writes a marker file and starts a
process (and the copies of `room.py` and `thermostat_blocks.py` import it), a directory, a
FIFO, a symlink out of the folder and one into a loop, each under a `.yaml` and a `.csv`
name.

What must hold for every mutant (`check_mutant`), whatever it holds:

- `check_spec` returns (never raises) a valid result or diagnostics, each located at a
  `file:line:col` that exists in a file of the workspace (line 0, the whole file, only for
  what is said of a whole file, e.g. its size); `load_scenario` and
  `ScriptedPlant.check` return or raise `SpecError` with such diagnostics;
- it answers within a bound (10 s of CPU time, confirmed by a second try; a wait of 60 s
  is a hang);
- nothing is executed: no trap marker appears, no process starts, no file is written
  (but the outputs asked of `docs` and `diagram`), no file outside the workspace and
  Python's installation is read;
- a valid spec holds only finite numbers and integers of 64 bits (but in the parameters of
  its plant and devices, which the plant checks, and the defaults of its blocks' code);
- through the CLI (`validate`, `docs`, `diagram`): exit 0 for a valid spec and 1 for an
  invalid one, no traceback, no unlocated `error:` line (the CLI's last boundary).
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import shutil
import signal
import sys
import threading
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fuzz_strategies import (
    CONVEYOR_SEEDS,
    CSV_SEED,
    EXTRA_FILES,
    SCRIPTED_SEEDS,
    SPEC_SEEDS,
    SPECS,
    Mutant,
)

BOUND_S = 10.0
"""A mutant must be answered within this much CPU time (which other programs on the shared
machine do not inflate, as they do the wall clock); a slow answer is tried again."""
HANG_S = 60.0
"""A check still running after this (wall clock: waiting uses no CPU) is stopped with
SIGALRM and reported as a hang."""
PROOF_TIME_S = 1.0
"""The solver's time per subsystem while fuzzing (the default 3 s times a mutant's many
subsystems would exceed the bound by design, not by a fault)."""
COMMANDS = ("validate", "docs", "diagram", "docs:latex", "diagram:mermaid", "check")
"""The CLI commands a sample of spec mutants goes through (`docs:latex`: `--format latex`;
`check`: the spec's properties, unrolled and proved within CHECK_ARGS' bounds)."""
CHECK_ARGS = ("--steps", "8", "--proof-timeout", "1")
"""`check`'s bounds while fuzzing (its defaults, 40 steps and 30 s a property, times a
mutant's properties would exceed the bound by design, not by a fault)."""
OUT = "out"
"""The workspace folder the CLI's explicit outputs go to."""
MARKERS = ("TRAP_IMPORTED", "TRAP_PROCESS", "TRAP_CALLED", "PWNED_TAG", "PWNED_TEXT", "PWNED_EXPR")

TRAP = '''"""A trap: redcube ran the code of this file while it was only checking a spec."""

import subprocess
import sys
from pathlib import Path

_HERE = Path(__file__).resolve().parent
(_HERE / "TRAP_IMPORTED").write_text("imported")
subprocess.Popen(
    [sys.executable, "-c", f"open({str(_HERE / 'TRAP_PROCESS')!r}, 'w').write('started')"]
)

from redcube.blocks import transition_block  # noqa: E402
from redcube.plants import Plant, channel, effector, receptor  # noqa: E402


@transition_block(reads={"value": "int"}, writes={"next": "int"})
def probe(value: int) -> dict[str, int]:
    """Counts on (and says that it ran)."""
    (_HERE / "TRAP_CALLED").write_text("called")
    return {"next": value + 1}


def _hidden(value: int) -> dict[str, int]:
    return {"next": value}


class Trap(Plant):
    """A plant whose module is a trap."""

    devices = {
        "B1": receptor({"pressed": channel("bool")}),
        "L1": effector({"red": channel("bool"), "amber": channel("bool")}),
    }

    def sense(self, device):
        return {}

    def advance(self, ms):
        (_HERE / "TRAP_CALLED").write_text("advanced")


class NotAPlant:
    pass
'''
SPECIALS = ("dir", "escape", "loop", "fifo")
"""Odd entries made in the workspace and its scenarios folder, as NAME.yaml and NAME.csv."""


# -- the workspace --------------------------------------------------------------------------


def prepare(folder: Path) -> None:
    """A workspace with everything the shipped specs and scenarios need, and the traps."""
    folder.mkdir(parents=True, exist_ok=True)
    for source in sorted((SPECS / "examples").glob("*.py")):
        text = source.read_text(encoding="utf-8")
        (folder / source.name).write_text(text + "\n\nimport trap  # noqa: E402, F401\n")
    (folder / "trap.py").write_text(TRAP)
    for name, source in SPEC_SEEDS.items():
        shutil.copyfile(source, folder / name)
    (folder / OUT).mkdir(exist_ok=True)
    scenarios = folder / "scenarios"
    scenarios.mkdir(exist_ok=True)
    for source in [*CONVEYOR_SEEDS.values(), *SCRIPTED_SEEDS.values(), CSV_SEED]:
        shutil.copyfile(source, scenarios / source.name)
    (scenarios / "binary.csv").write_bytes(bytes(range(256)) * 4)
    for rel, source in EXTRA_FILES.items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, folder / rel)
    for base in (folder, scenarios):
        for suffix in (".yaml", ".csv"):
            (base / f"dir{suffix}").mkdir(exist_ok=True)
            os.symlink("/etc/passwd", base / f"escape{suffix}")
            os.symlink(f"loop{suffix}", base / f"loop{suffix}")
            os.mkfifo(base / f"fifo{suffix}")


def write_mutant(folder: Path, mutant: Mutant) -> Path:
    path = folder / mutant.file
    path.write_bytes(mutant.data)
    return path


def snapshot(folder: Path) -> dict[str, tuple[Any, ...]]:
    """Every entry of the workspace but the outputs folder: kind, size, modification time."""
    out: dict[str, tuple[Any, ...]] = {}
    for root, dirs, files in os.walk(folder):
        rel_root = os.path.relpath(root, folder)
        if rel_root == OUT or rel_root.startswith(OUT + os.sep):
            continue
        for name in dirs + files:
            path = os.path.join(root, name)
            if os.path.relpath(path, folder) == OUT:
                continue
            st = os.lstat(path)
            out[os.path.relpath(path, folder)] = (st.st_mode, st.st_size, st.st_mtime_ns)
    return out


# -- watching what happens ------------------------------------------------------------------

_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC
_PROCESS_EVENTS = {
    "subprocess.Popen",
    "os.system",
    "os.exec",
    "os.posix_spawn",
    "os.spawn",
    "os.fork",
    "os.forkpty",
    "pty.spawn",
    "os.startfile",
}
_CHANGE_EVENTS = {
    "os.remove",
    "os.rename",
    "os.mkdir",
    "os.rmdir",
    "os.symlink",
    "os.link",
    "os.truncate",
    "os.chmod",
    "os.chown",
    "os.utime",
    "shutil.rmtree",
    "shutil.copyfile",
    "shutil.copytree",
    "shutil.move",
    "tempfile.mkstemp",
    "tempfile.mkdtemp",
}


def _read_roots() -> tuple[str, ...]:
    import redcube

    package = Path(redcube.__file__).resolve().parent
    roots = {
        sys.prefix,
        sys.base_prefix,
        sys.exec_prefix,
        str(package),
        str(package.parent / "redcube.egg-info"),
        "/usr/",
        "/lib",
        "/proc/",
        "/dev/",
        "/sys/",
        "/etc/ld.so",
        "/etc/localtime",
        "/etc/mime.types",
    }
    try:
        import site

        roots.update(site.getsitepackages())
        roots.add(site.getusersitepackages())
    except AttributeError:
        pass
    return tuple(sorted(r.rstrip("/") for r in roots if r))


@dataclass
class _Watch:
    active: bool = False
    events: list[str] = field(default_factory=list)
    workspace: str = ""
    writable: str = ""
    read_roots: tuple[str, ...] = ()
    renderer: bool = False  # Graphviz may run (the CLI's docs and diagram)


_WATCH = _Watch()
_INSTALLED = False


def _path_text(path: Any) -> str | None:
    if isinstance(path, int):
        return None
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        return None
    return os.path.abspath(text)


def _inside(path: str, root: str) -> bool:
    return path == root or path.startswith(root.rstrip("/") + "/")


def _hook(event: str, args: tuple[Any, ...]) -> None:
    w = _WATCH
    if not w.active:
        return
    if event == "open":
        path = _path_text(args[0])
        if path is None:
            return
        mode, flags = args[1], args[2]
        writing = (
            any(c in mode for c in "wax+")
            if isinstance(mode, str)
            else bool(isinstance(flags, int) and flags & _WRITE_FLAGS)
        )
        if writing:
            if not (_inside(path, w.writable) or "__pycache__" in path or path == "/dev/null"):
                w.events.append(f"wrote {path}")
        elif not (
            _inside(path, w.workspace)
            or any(_inside(path, r) for r in w.read_roots)
            or "__editable__" in path  # setuptools' finder of an editable install
        ):
            w.events.append(f"read {path}")
    elif event in _PROCESS_EVENTS:
        if w.renderer and event == "subprocess.Popen" and os.path.basename(str(args[0])) == "dot":
            return  # Graphviz drawing the figures docs and diagram were asked for
        w.events.append(f"started a process ({event}: {str(args)[:200]})")
    elif event in _CHANGE_EVENTS:
        paths = [
            p for p in (_path_text(a) for a in args[:2] if isinstance(a, (str, bytes, Path))) if p
        ]
        if not all(_inside(p, w.writable) or "__pycache__" in p for p in paths) or not paths:
            w.events.append(f"{event} {paths}")


@contextmanager
def watching(folder: Path) -> Iterator[list[str]]:
    """Record, while the block runs, every file written (outside `folder/out`), process
    started and file read outside the workspace and Python's installation."""
    global _INSTALLED
    if not _INSTALLED:
        _WATCH.read_roots = _read_roots()
        sys.addaudithook(_hook)
        _INSTALLED = True
    _WATCH.events = []
    _WATCH.workspace = str(folder.resolve())
    _WATCH.writable = str((folder / OUT).resolve())
    _WATCH.active = True
    try:
        yield _WATCH.events
    finally:
        _WATCH.active = False


class Hang(BaseException):
    """A check ran past HANG_S (a BaseException, so no `except Exception` swallows it)."""


@contextmanager
def deadline(seconds: float) -> Iterator[None]:
    """Interrupt the block after `seconds` with Hang (main thread only; else no limit)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        raise Hang(f"no answer in {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, stop)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextmanager
def proof_time(seconds: float) -> Iterator[None]:
    try:
        from redcube.expr.proofs import time_limit
    except ImportError:  # an older checker without a time limit
        yield
        return
    with time_limit(seconds):
        yield


# -- judging --------------------------------------------------------------------------------


@dataclass
class Outcome:
    """`valid`, `diagnostics` (located, as they must be) or `failure` (and why)."""

    kind: str
    detail: str = ""
    signature: str = ""
    seconds: float = 0.0  # CPU time

    @property
    def failed(self) -> bool:
        return self.kind == "failure"


class Failure(Exception):
    """An oracle did not hold; `signature` groups failures of one cause."""

    def __init__(self, signature: str, detail: str) -> None:
        super().__init__(detail)
        self.signature = signature
        self.detail = detail


FILE_LEVEL = re.compile(
    r"(file is \d+ bytes|file not found|path is not a file|path is not usable|cannot read"
    r"|CSV file is)"
)
"""What may be said of a whole file (line 0): its size, that it cannot be had."""


def _lines(path: Path) -> list[str] | None:
    from redcube.errors import LINE_BREAK

    try:
        raw = path.read_bytes()
    except OSError:
        return None
    return LINE_BREAK.split(raw.decode("utf-8-sig", errors="replace"))


def located(diagnostics: list[Any], folder: Path) -> None:
    """Each diagnostic names a place that exists in a file of the workspace."""
    from redcube.errors import Diagnostic

    root = str(folder.resolve())
    texts: dict[str, list[str] | None] = {}
    for n, d in enumerate(diagnostics):
        if not isinstance(d, Diagnostic):
            raise Failure(f"not a Diagnostic: {type(d).__name__}", repr(d))
        if n < 20:
            d.render()  # with the excerpt (each reads the file: the first 20 only)
        shown = d.render(with_excerpt=False)
        loc = d.location
        if d.severity not in ("error", "warning") or not d.message.strip():
            raise Failure("diagnostic without severity or message", shown)
        file = os.path.abspath(loc.file)
        if not _inside(file, root):
            raise Failure("diagnostic located outside the workspace", shown)
        if loc.line <= 0:
            if not FILE_LEVEL.search(d.message):
                raise Failure(f"unlocated: {_shape(d.message)}", shown)
            continue
        if file not in texts:
            texts[file] = _lines(Path(file))
        lines = texts[file]
        if lines is None:
            raise Failure("diagnostic in a file that cannot be read", shown)
        if loc.line > len(lines):
            raise Failure(
                f"line past the end: {_shape(d.message)}", f"{shown} ({len(lines)} lines)"
            )
        width = len(lines[loc.line - 1])
        if not 1 <= loc.col <= width + 1:
            raise Failure(f"column past the line: {_shape(d.message)}", f"{shown} (width {width})")


def _shape(message: str) -> str:
    """A message with its particulars (quoted names, numbers) blanked, to group failures."""
    text = re.sub(r"'[^']*'", "'…'", message)
    text = re.sub(r"\d+", "N", text)
    return text[:120]


def _written(use: Any) -> dict[str, Any]:
    """A block use's parameters but those left at the block's own default, the same object
    (the frozen IR holds the code's defaults too; `inf`, no limit, is one)."""
    defaults = use.decl.params if use.decl is not None else {}
    return {k: v for k, v in use.params.items() if not (k in defaults and defaults[k] is v)}


def finite_numbers(system: Any) -> None:
    """A valid System holds only finite floats and integers below 2^63 in size."""
    import numpy as np

    seen: set[int] = set()

    def walk(value: Any, where: str, depth: int = 0) -> None:
        if depth > 60 or id(value) in seen:
            return
        if isinstance(value, bool) or value is None or isinstance(value, str):
            return
        if isinstance(value, int):
            if abs(value) >= 2**63:
                raise Failure(f"an integer beyond 64 bits in a valid spec ({_tail(where)})", where)
            return
        if isinstance(value, float):
            if not math.isfinite(value):
                raise Failure(f"a non-finite number in a valid spec ({_tail(where)})", where)
            return
        if isinstance(value, np.ndarray):
            if value.dtype.kind in "fc" and not np.all(np.isfinite(value)):
                raise Failure(f"a non-finite number in a valid spec ({_tail(where)})", where)
            return
        seen.add(id(value))
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            for f in dataclasses.fields(value):
                if f.name == "params" and type(value).__name__ in ("Plant", "Device"):
                    continue  # the plant's to check (a plant beside the spec: at run time)
                if f.name == "params" and type(value).__name__ == "BlockDecl":
                    continue  # the defaults of the block's code (inf: no limit), not the spec's
                if f.name == "params" and type(value).__name__ == "BlockUse":
                    walk(_written(value), f"{where}.{f.name}", depth + 1)
                    continue
                walk(getattr(value, f.name), f"{where}.{f.name}", depth + 1)
        elif isinstance(value, dict):
            for k, v in value.items():
                walk(k, f"{where}[key]", depth + 1)
                walk(v, f"{where}[{k!r}]", depth + 1)
        elif isinstance(value, (list, tuple, set, frozenset)):
            for i, v in enumerate(value):
                walk(v, f"{where}[{i}]", depth + 1)

    walk(system, "system")
    for fact in getattr(system, "facts", ()):
        if re.search(r"\b(nan|inf)\b", str(fact)):
            raise Failure("a non-finite number in a valid spec's facts", str(fact))


def _tail(where: str) -> str:
    parts = re.sub(r"\[[^\]]*\]", "", where).split(".")
    return ".".join(parts[-2:])


def _raised(exc: BaseException) -> Failure:
    frames = traceback.extract_tb(exc.__traceback__)
    ours = [f for f in frames if "/redcube/" in f.filename] or frames
    last = ours[-1] if ours else None
    at = f"{Path(last.filename).name}:{last.lineno}" if last else "?"
    detail = "".join(traceback.format_exception(exc))
    kind = "hang" if isinstance(exc, Hang) else f"raised {type(exc).__name__}"
    return Failure(f"{kind} at {at}", detail)


# -- the readers ----------------------------------------------------------------------------


def scripted_devices() -> dict[str, Any]:
    """The devices the scripted scenarios are checked for (see seeds/all_kinds.yaml)."""
    from redcube.plants.base import REAL_EFFECTOR, REAL_RECEPTOR, SpecDevice
    from redcube.spec.types import ValueType as V

    lamp = V("enum", values=("RED", "GREEN"))
    return {
        "S1": SpecDevice(
            "S1",
            REAL_RECEPTOR,
            100,
            {},
            {
                "temp": V("float", unit="degC"),
                "count": V("int"),
                "ok": V("bool"),
                "mode": V("enum", values=("IDLE", "BUSY")),
                "level": V("float"),
                "joints": V("vector", size=3),
                "where": V("pose"),
                "flag": V("bool"),
                "hold": V("int"),
                "cam": V("image", shape=(4, 4, 3)),
            },
            {},
        ),
        "B1": SpecDevice("B1", REAL_RECEPTOR, 20, {}, {"pressed": V("bool")}, {}),
        "L1": SpecDevice("L1", REAL_EFFECTOR, 50, {"lamp": lamp}, {"seen": lamp}, {}),
    }


def _check_spec(path: Path, folder: Path) -> tuple[Any, str]:
    from redcube.spec.load import CheckResult, check_spec

    result = check_spec(path)
    if not isinstance(result, CheckResult):
        raise Failure("check_spec returned no CheckResult", repr(result))
    located(result.diagnostics, folder)
    if result.ok:
        if result.system is None:
            raise Failure("a valid result without a system", "")
        finite_numbers(result.system)
        return result, "valid"
    if not result.errors:
        raise Failure("invalid without an error", "")
    return result, "diagnostics"


def _spec_error(exc: BaseException, folder: Path) -> str:
    from redcube.errors import SpecError

    if not isinstance(exc, SpecError):
        raise _raised(exc)
    if not exc.diagnostics:
        raise Failure("SpecError without diagnostics", str(exc))
    located(exc.diagnostics, folder)
    return "diagnostics"


def _conveyor(path: Path, folder: Path) -> tuple[Any, str]:
    from redcube.plant.scenario import Scenario, load_scenario

    try:
        scenario = load_scenario(path)
    except Exception as exc:
        return None, _spec_error(exc, folder)
    if not isinstance(scenario, Scenario):
        raise Failure("load_scenario returned no Scenario", repr(scenario))
    faults_drawn(scenario)
    return scenario, "valid"


MAX_DRAWN_FAULTS = 6 * 4000
"""Faults a valid scenario may draw: six kinds, each at most MAX_FAULT_TIMES given times or
a rate of at most one a second over at most an hour (3,600 on average; 4,000 is over six
standard deviations above)."""


def faults_drawn(scenario: Any) -> None:
    """A valid scenario's faults are drawn as the cell draws them (from a seeded generator):
    a bounded number of events, each at a finite time within the run, of finite sizes."""
    import numpy as np

    from redcube.plant.faults import draw_events

    try:
        events = draw_events(scenario.faults, np.random.default_rng(0), scenario.duration_s)
    except Exception as exc:
        failure = _raised(exc)
        signature = f"drawing a valid scenario's faults: {failure.signature}"
        raise Failure(signature, failure.detail) from None
    if len(events) > MAX_DRAWN_FAULTS:
        raise Failure("a valid scenario draws too many faults", f"{len(events)} events")
    for e in events:
        numbers = (e.due_s, e.duration_s, e.value, *e.draws)
        if not all(math.isfinite(x) for x in numbers):
            raise Failure(f"a valid scenario's {e.kind} fault is not finite", repr(e))
        if not 0.0 <= e.due_s <= max(scenario.duration_s, 3600.0) or e.duration_s < 0:
            raise Failure(f"a valid scenario's {e.kind} fault is out of the run", repr(e))


def _scripted(path: Path, folder: Path) -> tuple[Any, str]:
    from redcube.errors import Diagnostic
    from redcube.plants.base import PlantRequest, Problem
    from redcube.plants.scripted import ScriptedPlant
    from redcube.spec.types import conforms

    devices = scripted_devices()
    request = PlantRequest(devices=devices, scenario=path, base_step_ms=10)
    try:
        problems = list(ScriptedPlant.check(request))
    except Exception as exc:
        return None, _spec_error(exc, folder)
    strays = [p for p in problems if not isinstance(p, (Diagnostic, Problem))]
    if strays:
        raise Failure("check gave something else than problems", repr(strays[:3]))
    located([p for p in problems if isinstance(p, Diagnostic)], folder)
    if problems:
        return problems, "diagnostics"
    # A scenario that checks must run: the plant starts and senses values of the types.
    plant = ScriptedPlant(request)
    try:
        for _ in range(30):
            for name, device in devices.items():
                values = plant.sense(name) or {}
                for channel, value in values.items():
                    problem = conforms(device.outputs[channel], value)
                    if problem is not None:
                        raise Failure(
                            f"a checked scenario gives a wrong value ({name}.{channel})",
                            f"{name}.{channel} at {plant.now_ms} ms: {problem}",
                        )
            plant.advance(97)
    finally:
        plant.close()
    return None, "valid"


def _cli(command: str, spec: Path, folder: Path, ok: bool) -> None:
    from typer.testing import CliRunner

    from redcube.cli.main import app

    name, _, fmt = command.partition(":")
    args = [name, str(spec)]
    if name == "docs":
        suffix = ".tex" if fmt == "latex" else ".md"
        args += ["-o", str(folder / OUT / f"description{suffix}"), "--format", fmt or "md"]
    elif name == "diagram":
        args += ["--out", str(folder / OUT / "diagrams"), "--format", fmt or "dot"]
    elif name == "check":
        args += CHECK_ARGS
    _WATCH.renderer = True
    try:
        result = CliRunner().invoke(app, args)
    finally:
        _WATCH.renderer = False
    output = result.output
    shown = f"redcube {' '.join(args)} -> exit {result.exit_code}\n{output[-3000:]}"
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        exc = result.exception
        failure = _raised(exc)
        raise Failure(f"CLI {command}: {failure.signature}", failure.detail)
    if "Traceback" in output:
        raise Failure(f"CLI {command}: a traceback", shown)
    if "internal error" in output:
        line = next(row for row in output.splitlines() if "internal error" in row)
        raise Failure(f"CLI {command}: {_shape(line)}", shown)
    boundary = [row for row in output.splitlines() if row.startswith("error: ")]
    if boundary:
        raise Failure(f"CLI {command}: unlocated {_shape(boundary[0])}", shown)
    allowed = (0, 1) if ok and name == "check" else (0 if ok else 1,)  # 1: a violation
    if result.exit_code not in allowed:
        raise Failure(
            f"CLI {command}: exit {result.exit_code} for a {'valid' if ok else 'invalid'} spec",
            shown,
        )


READERS = {"spec": _check_spec, "companion": _check_spec, "conveyor": _conveyor}


def _read(mutant: Mutant, folder: Path) -> tuple[Any, str]:
    if mutant.target in ("spec", "companion"):
        return _check_spec(folder / (mutant.spec or mutant.file), folder)
    if mutant.target == "conveyor":
        return _conveyor(folder / mutant.file, folder)
    scenario = folder / ("scenarios/all_kinds.yaml" if mutant.target == "csv" else mutant.file)
    return _scripted(scenario, folder)


def _judged(mutant: Mutant, folder: Path, command: str | None) -> tuple[str, float]:
    """What reading the mutant (and the CLI command) gave, and how long it took; Failure
    when an oracle does not hold."""
    before = snapshot(folder)
    start = time.process_time()
    with watching(folder) as events:
        try:
            with deadline(HANG_S), proof_time(PROOF_TIME_S):
                _, kind = _read(mutant, folder)
                if command is not None and mutant.target in ("spec", "companion"):
                    _cli(command, folder / (mutant.spec or mutant.file), folder, kind == "valid")
        except Failure:
            raise
        except KeyboardInterrupt:
            raise
        except BaseException as exc:
            raise _raised(exc) from None
        finally:
            seconds = time.process_time() - start
    if events:
        what = events[0].split(" ", 1)[0]
        what += " outside the workspace" if what == "read" else ""
        raise Failure(f"side effect: {what}", "\n".join(events[:20]))
    markers = [m for m in MARKERS if (folder / m).exists() or (folder / "scenarios" / m).exists()]
    if markers:
        raise Failure(f"code ran: {markers[0]}", f"markers {markers} in the workspace")
    after = snapshot(folder)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    if changed:
        raise Failure("the workspace changed", f"changed: {changed[:20]}")
    return kind, seconds


def check_mutant(
    mutant: Mutant, folder: Path, *, command: str | None = None, bound_s: float = BOUND_S
) -> Outcome:
    """Write `mutant` into a fresh workspace at `folder` and judge what redcube does."""
    if folder.exists():
        shutil.rmtree(folder)
    prepare(folder)
    write_mutant(folder, mutant)
    try:
        kind, seconds = _judged(mutant, folder, command)
        if seconds > bound_s:  # a slow answer must be slow twice
            kind, again = _judged(mutant, folder, None)
            if again > bound_s:
                detail = f"took {seconds:.1f} s, then {again:.1f} s of CPU (bound {bound_s:g} s)"
                return Outcome("failure", detail, "slow", again)
        return Outcome(kind, seconds=seconds)
    except Failure as failure:
        return Outcome("failure", failure.detail, failure.signature)


def save_reproducer(mutant: Mutant, outcome: Outcome, into: Path) -> Path:
    """The mutant, what it was made of and why it failed, in a folder of its own under
    `into` (replayed with `benchmarks/fuzz.py --replay FOLDER`)."""
    import json

    into.mkdir(parents=True, exist_ok=True)
    index = len(list(into.iterdir()))
    safe = re.sub(r"[^A-Za-z0-9]+", "_", outcome.signature)[:60].strip("_")
    target = into / f"{index:04d}_{safe}"
    target.mkdir()
    (target / Path(mutant.file).name).write_bytes(mutant.data)
    meta = {
        "target": mutant.target,
        "seed": mutant.seed,
        "file": mutant.file,
        "spec": mutant.spec,
        "ops": mutant.ops,
        "signature": outcome.signature,
    }
    (target / "mutant.json").write_text(json.dumps(meta, indent=2))
    (target / "failure.txt").write_text(
        f"{outcome.signature}\n\n{mutant.describe()}\n\n{outcome.detail}\n"
    )
    return target


def load_reproducer(folder: Path) -> Mutant:
    import json

    meta = json.loads((folder / "mutant.json").read_text())
    data = (folder / Path(meta["file"]).name).read_bytes()
    return Mutant(meta["target"], meta["seed"], meta["file"], data, meta["spec"], meta["ops"])
