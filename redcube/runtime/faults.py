"""Turning an exception raised during a run into one clear message (the run's error boundary).

A run that meets an exception — in a block, in a plant, in PyBullet — stops with a message
that names the simulated time, where it happened, the values involved (shortened) and the
line of the user's own code that raised: the last frame of the traceback in the file of
the block or plant, not redcube's internals.
"""

from __future__ import annotations

import inspect
import reprlib
import traceback
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from redcube.errors import RunError

_PACKAGE = str(Path(__file__).resolve().parents[1])
_SHORT = reprlib.Repr()
_SHORT.maxstring, _SHORT.maxother, _SHORT.maxlist, _SHORT.maxdict = 60, 60, 6, 6


def shorten(value: Any) -> str:
    """A value as a short text: arrays by shape, poses by translation, the rest by repr."""
    shape = getattr(value, "shape", None)
    if shape is not None and getattr(value, "size", 0) > 6:
        return f"array{tuple(shape)}"
    translation = getattr(value, "translation", None)
    if translation is not None and hasattr(value, "rotation"):
        return "pose(xyz=" + ", ".join(f"{float(v):.4g}" for v in translation) + ")"
    return _SHORT.repr(value)


def values_text(values: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={shorten(v)}" for k, v in values.items())


def user_line(exc: BaseException, files: Iterable[str] = ()) -> str | None:
    """`file:line: code` of the last frame in one of `files` (the user's code); else the last
    frame outside redcube; None when every frame is redcube's."""
    frames = traceback.extract_tb(exc.__traceback__)
    wanted = {str(Path(f).resolve()) for f in files if f}
    chosen = None
    for frame in frames:
        path = str(Path(frame.filename).resolve())
        if path in wanted:
            chosen = frame
    if chosen is None:
        outside = [f for f in frames if not str(Path(f.filename).resolve()).startswith(_PACKAGE)]
        chosen = outside[-1] if outside else None
    if chosen is None:
        return None
    code = (chosen.line or "").strip()
    return f"{chosen.filename}:{chosen.lineno}" + (f": {code}" if code else "")


def source_file(obj: Any) -> str | None:
    """The file an object (function, class, instance) was written in."""
    target = obj if inspect.isfunction(obj) or inspect.isclass(obj) else type(obj)
    try:
        return inspect.getsourcefile(target)
    except (TypeError, OSError):
        return None


def describe(exc: BaseException) -> str:
    """`Type: message` of an exception (whose own `__str__` may fail: it is user code)."""
    try:
        text = str(exc)
    except Exception:
        text = "(its message could not be shown)"
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def plant_fault(plant: Any, doing: str, t_ms: int, exc: BaseException) -> RunError:
    """The RunError for a plant that raised while `doing` (e.g. 'sensing R1')."""
    line = user_line(exc, [source_file(plant) or ""])
    return RunError(
        f"t = {t_ms / 1000:.3f} s: plant {type(plant).__name__} raised {describe(exc)} "
        f"while {doing}" + (f"\n  at {line}" if line else "")
    )


def internal_fault(exc: BaseException) -> str:
    """The message for an exception that no boundary expected: a bug of redcube's."""
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" at {frames[-1].filename}:{frames[-1].lineno}" if frames else ""
    return f"internal error (a bug in redcube, please report it): {describe(exc)}{where}"
