"""A subsystem ready to run: conditions compiled to closures, blocks wired to getters.

`SubsystemRunner.step` makes one step of the behaviour loop (see docs/semantics.md) and
returns what it wants committed; it never writes shared state itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from redcube.errors import RunError
from redcube.expr.bound import buffers_tested, compile_predicate, getter, refs_of
from redcube.expr.render import to_unicode
from redcube.runtime.faults import describe, shorten, source_file, user_line, values_text
from redcube.runtime.values import copy_value
from redcube.spec import ir
from redcube.spec.types import ValueType, conforms

Getter = Callable[[Any], Any]


@dataclass
class Ctx:
    """What conditions and blocks read during one step."""

    memory: dict[str, Any]
    inputs: dict[str, dict[str, Any]]
    fresh: dict[str, bool]
    steps: int = 0
    t: float = 0.0
    locals: dict[str, Any] = field(default_factory=dict)


@dataclass
class StepResult:
    """What one step asks the commit phase to apply."""

    memory: dict[str, Any] | None  # the next memory, or None when unchanged
    writes: dict[str, dict[str, Any]]  # output buffer -> fields
    consumed: tuple[str, ...]
    behaviour: str
    steps: int
    selected: bool
    ended: bool
    conditions: dict[str, bool] | None = None
    atoms: str | None = None


class _Unwritten(Exception):
    """A block input read a buffer never written (raised inside a step, reported once)."""

    def __init__(self, key: KeyError, where: str) -> None:
        super().__init__(where)
        self.key = key
        self.where = where


class WriteRefused(Exception):
    """A value refused on its way to a field of memory or of an output buffer (raised
    inside a step by the field's checker, located once by the step)."""

    def __init__(self, target: str, name: str, value: Any, problem: str, origin: str) -> None:
        super().__init__(problem)
        self.target, self.name, self.value = target, name, value
        self.problem, self.origin = problem, origin


Checker = Callable[[Any], Any]
"""A field's write check: returns the value when it fits the field, else raises WriteRefused."""

_F64 = np.dtype(np.float64)
_U8 = np.dtype(np.uint8)
_ndarray, _SE3, _isfinite = np.ndarray, pin.SE3, math.isfinite


def write_checker(vtype: ValueType, refuse: Checker) -> Checker:
    """The check of every value written to a field of type `vtype`, made once per field.

    A fast path accepts, in a few hundred nanoseconds at most, the common representation
    of each kind (a finite Python float, a float64 array of the declared size whose sum is
    finite, a pinocchio.SE3 equal to itself, which NaN and infinity never are); anything
    else goes to `refuse`, which decides with `conforms` (so the fast path need only be
    sound, never complete) and raises when the value does not fit.
    """
    kind = vtype.kind
    if kind == "float":

        def check(v: Any) -> Any:
            if (type(v) is float and v - v == 0.0) or type(v) is int:
                return v
            return refuse(v)

    elif kind == "int":

        def check(v: Any) -> Any:
            return v if type(v) is int else refuse(v)

    elif kind == "bool":

        def check(v: Any) -> Any:
            return v if type(v) is bool else refuse(v)

    elif kind == "enum":
        values = frozenset(vtype.values)

        def check(v: Any) -> Any:
            return v if type(v) is str and v in values else refuse(v)

    elif kind == "vector" and vtype.size:
        shape = (vtype.size,)

        def check(v: Any) -> Any:
            if (
                type(v) is _ndarray
                and v.shape == shape
                and v.dtype is _F64
                and _isfinite(sum(v.tolist()))
            ):
                return v
            return refuse(v)

    elif kind == "pose":

        def check(v: Any) -> Any:
            return v if type(v) is _SE3 and v.isApprox(v) else refuse(v)

    elif kind == "image" and vtype.shape:
        image_shape = tuple(vtype.shape)

        def check(v: Any) -> Any:
            if type(v) is _ndarray and v.dtype is _U8 and v.shape == image_shape:
                return v
            return refuse(v)

    elif kind == "any":
        return _same
    else:
        return refuse
    return check


def field_checker(vtype: ValueType, target: str, name: str, origin: str = "") -> Checker:
    """The check of the values written to field `name` of `target` (memory or an output
    buffer): the value back when it fits `vtype`, else WriteRefused naming the field and
    `origin` (the block result it came from, if any)."""
    return write_checker(vtype, _refuser(vtype, target, name, origin))


def _same(value: Any) -> Any:
    """The check of a value known to fit (a constant, checked when the spec was loaded)."""
    return value


def _refuser(vtype: ValueType, target: str, name: str, origin: str) -> Checker:
    """The slow path of a field's check: `conforms` decides; a misfit raises WriteRefused."""

    def refuse(value: Any) -> Any:
        problem = conforms(vtype, value)
        if problem is None:
            return value
        raise WriteRefused(target, name, value, problem, origin)

    return refuse


class _Block:
    __slots__ = ("use", "fn", "args", "outputs", "where", "params")

    def __init__(self, use: ir.BlockUse, behaviour: str, sub: str) -> None:
        if use.fn is None:  # a spec read without load_code names its blocks but holds none
            raise ValueError(f"{sub}.{behaviour}: block '{use.id}' ({use.call}) is not loaded")
        self.use = use
        self.fn: Callable[..., Mapping[str, Any]] = use.fn
        self.params = dict(use.params)
        self.args = [(port, getter(ref), ref) for port, ref in use.inputs.items()]
        self.outputs = list(use.outputs.items())
        self.where = f"{sub}.{behaviour}: block '{use.id}' ({use.call})"


class _Transition:
    def __init__(
        self,
        tr: ir.Transition,
        behaviour: str,
        sub: str,
        fields: Mapping[str, ir.Field],
        origins: Mapping[str, str],
    ) -> None:
        self.tr = tr
        self.target = tr.target
        self.blocks = [_Block(b, behaviour, sub) for b in tr.blocks]
        own = {local for b in tr.blocks for local in b.outputs.values()}
        self.when = compile_predicate(tr.when) if tr.when is not None else None
        self.when_after = tr.when is not None and any(
            r.kind == "local" and r.name in own for r in refs_of(tr.when)
        )
        self.assigns = [
            (f, _source(s), _checker(s, fields[f].vtype, tr.target, f, origins))
            for f, s in tr.assigns.items()
        ]


def _source(source: ir.Source) -> Getter:
    if isinstance(source, ir.Constant):
        value = source.value
        return lambda ctx: copy_value(value)
    return getter(source)


def _checker(
    source: ir.Source, vtype: ValueType, target: str, name: str, origins: Mapping[str, str]
) -> Checker:
    """The write check of one `set:` entry; `origins` names the block behind each result."""
    if isinstance(source, ir.Constant):
        return _same
    origin = origins.get(source.name, "") if source.kind == "local" else ""
    return field_checker(vtype, target, name, origin)


def _origins(transitions: tuple[ir.Transition, ...]) -> list[dict[str, str]]:
    """For each transition function, the block results it may read (its own and earlier
    ones of the behaviour), each as "result 'port' of block 'id' (call)"."""
    known: dict[str, str] = {}
    out = []
    for tr in transitions:
        for use in tr.blocks:
            for port, local in use.outputs.items():
                known[local] = f"result '{port}' of block '{use.id}' ({use.call})"
        out.append(dict(known))
    return out


class _Behaviour:
    def __init__(
        self, b: ir.Behaviour, sub: str, targets: Mapping[str, Mapping[str, ir.Field]]
    ) -> None:
        self.b = b
        self.name = b.name
        self.where = f"{sub}.{b.name}"
        self.initial = compile_predicate(b.initial)
        self.terminal = compile_predicate(b.terminal)
        self.transitions = [
            _Transition(t, b.name, sub, targets[t.target], origins)
            for t, origins in zip(b.transitions, _origins(b.transitions), strict=True)
        ]
        self.consumes = tuple(sorted(b.reads_buffers()))


class SubsystemRunner:
    """Runs one subsystem's behaviour loop over its own state."""

    def __init__(
        self, sub: ir.Subsystem, *, check_contracts: bool = False, check_writes: bool = True
    ) -> None:
        """`check_contracts` checks every block's results (`--debug`); the checks of the
        values written to memory and output buffers are always on, and `check_writes`
        exists only so that benchmarks/interpreter.py can measure what they cost."""
        self.sub = sub
        self.key = sub.key
        """The subsystem's key (`ir.Subsystem.key`): how the run names it everywhere."""
        self.where = f"{sub.agent}.{sub.name}"
        self.period_ms = sub.period_ms
        self.check = check_contracts
        self.check_writes = check_writes
        self.targets = {"memory": sub.memory, **{n: b.fields for n, b in sub.outputs.items()}}
        self.behaviours = [_Behaviour(b, self.where, self.targets) for b in sub.behaviours.values()]
        self.memory: dict[str, Any] = {n: copy_value(f.init) for n, f in sub.memory.items()}
        self.inputs: dict[str, dict[str, Any]] = {n: {} for n in sub.inputs}
        self.fresh: dict[str, bool] = {n: False for n in sub.inputs}
        self.active: _Behaviour | None = None
        self.steps = 0
        initials = [b.b.initial for b in self.behaviours]
        self._tested = sorted({buf for node in initials for buf in buffers_tested(node)})
        self._names = list({r.dotted: r for node in initials for r in refs_of(node)}.values())
        self.want_atoms = False  # set when tracing: record the atoms of every selection
        self.selections: dict[str, int] = {b.name: 0 for b in self.behaviours}
        self.behaviour_steps: dict[str, int] = {b.name: 0 for b in self.behaviours}

    # -- the step ----------------------------------------------------------------------
    def step(self, t: float) -> StepResult:
        ctx = Ctx(self.memory, self.inputs, self.fresh, self.steps, t)
        selected, conditions, atoms = False, None, None
        if self.active is None:
            self.active, conditions, atoms = self._select(ctx)
            self.steps, selected = 0, True
            self.selections[self.active.name] += 1
        self.behaviour_steps[self.active.name] += 1
        behaviour = self.active
        ctx.steps = self.steps + 1
        next_memory: dict[str, Any] | None = None
        writes: dict[str, dict[str, Any]] = {}
        for tr in behaviour.transitions:
            values = self._transition(tr, ctx, behaviour)
            if values is None:
                continue
            if tr.target == "memory":
                next_memory = dict(self.memory) if next_memory is None else next_memory
                next_memory.update(values)
            else:
                writes[tr.target] = values
        ctx.memory = next_memory if next_memory is not None else self.memory
        ctx.locals = {}
        try:
            ended = bool(behaviour.terminal(ctx))
        except KeyError as exc:
            raise self._unwritten(exc, ctx, f"{behaviour.where}: its terminal condition") from None
        return StepResult(
            next_memory,
            writes,
            behaviour.consumes,
            behaviour.name,
            ctx.steps,
            selected,
            ended,
            conditions,
            atoms,
        )

    def commit(self, result: StepResult) -> None:
        """Apply the subsystem's own part of a step: memory, step count, consumed freshness."""
        if result.memory is not None:
            self.memory = result.memory
        for name in result.consumed:
            self.fresh[name] = False
        self.steps = result.steps
        if result.ended:
            self.active = None

    def deliver(self, buffer: str, values: dict[str, Any]) -> None:
        """A peer's write arriving in one of this subsystem's input buffers."""
        self.inputs[buffer] = values
        self.fresh[buffer] = True

    # -- parts of the step -------------------------------------------------------------
    def _select(self, ctx: Ctx) -> tuple[_Behaviour, dict[str, bool], str | None]:
        try:
            values = {b.name: bool(b.initial(ctx)) for b in self.behaviours}
        except KeyError as exc:
            raise self._unwritten(exc, ctx, f"{self.where}: an initial condition") from None
        holding = [b for b in self.behaviours if values[b.name]]
        atoms = self._atoms_text(ctx) if self.want_atoms or len(holding) != 1 else None
        if len(holding) != 1:
            conds = "; ".join(
                f"{b.name}: {to_unicode(b.b.initial)} = {str(values[b.name]).lower()}"
                for b in self.behaviours
            )
            what = (
                "no initial condition holds"
                if not holding
                else (
                    "several initial conditions hold (" + ", ".join(b.name for b in holding) + ")"
                )
            )
            raise RunError(f"t = {ctx.t:.3f} s: {self.where}: {what}: {conds}; atoms: {atoms}")
        return holding[0], values, atoms

    def _atoms_text(self, ctx: Ctx) -> str:
        """Every atom of the initial conditions with its value now: new(x) and each name read."""
        parts = [f"new({b}) = {str(ctx.fresh[b]).lower()}" for b in self._tested]
        for ref in self._names:
            try:
                value = getter(ref)(ctx)
            except KeyError:
                value = "unwritten"
            parts.append(
                f"{ref.dotted} = {str(value).lower() if isinstance(value, bool) else value}"
            )
        return ", ".join(parts) or "none"

    def _transition(
        self, tr: _Transition, ctx: Ctx, behaviour: _Behaviour
    ) -> dict[str, Any] | None:
        # The hot path of every step: reads go straight to the getters; a KeyError (a
        # buffer never written) is turned into a located RunError only when it happens.
        try:
            if tr.when is not None and not tr.when_after and not tr.when(ctx):
                return None
            for block in tr.blocks:
                self._call(block, ctx, behaviour)
            if tr.when is not None and tr.when_after and not tr.when(ctx):
                return None
            if self.check_writes:
                return {f: check(src(ctx)) for f, src, check in tr.assigns}
            return {f: src(ctx) for f, src, _ in tr.assigns}
        except WriteRefused as exc:
            raise self._bad_write(exc, ctx, behaviour) from None
        except _Unwritten as exc:
            raise self._unwritten(exc.key, ctx, exc.where) from None
        except KeyError as exc:
            raise self._unwritten(
                exc, ctx, f"{behaviour.where}: the transition function to {tr.target}"
            ) from None

    def _bad_write(self, exc: WriteRefused, ctx: Ctx, behaviour: _Behaviour) -> RunError:
        """The message of a refused write: when, where, what, which value, and from where."""
        return RunError(
            f"t = {ctx.t:.3f} s: {behaviour.where}: refused to write "
            f"{exc.target}.{exc.name} = {shorten(exc.value)}"
            + (f" ({exc.origin})" if exc.origin else "")
            + f": {exc.problem}"
        )

    def _call(self, block: _Block, ctx: Ctx, behaviour: _Behaviour) -> None:
        try:
            kwargs = {port: get(ctx) for port, get, _ in block.args}
        except KeyError as exc:
            raise _Unwritten(exc, block.where) from None
        if block.params:
            kwargs.update(block.params)
        try:
            result = block.fn(**kwargs)
        except RunError:
            raise
        except (Exception, SystemExit) as exc:
            raise self._raised(block, ctx, kwargs, exc) from None
        if self.check:
            self._check_result(block, result, ctx.t)
        loc = ctx.locals
        try:
            for port, local in block.outputs:
                loc[local] = result[port]
        except (KeyError, TypeError):
            self._check_result(block, result, ctx.t)
            raise

    def _raised(
        self, block: _Block, ctx: Ctx, kwargs: dict[str, Any], exc: BaseException
    ) -> RunError:
        line = user_line(exc, [source_file(block.fn) or ""])
        return RunError(
            f"t = {ctx.t:.3f} s: {block.where} raised {describe(exc)}"
            + (f"\n  given: {values_text(kwargs)}" if kwargs else "")
            + (f"\n  at {line}" if line else "")
        )

    def _check_result(self, block: _Block, result: Any, t: float) -> None:
        """A block's result against its declaration (`--debug`): a dict of exactly the
        declared results, each of its declared type (finite, see `conforms`)."""
        decl = block.use.decl
        assert decl is not None
        where = f"t = {t:.3f} s: {block.where}"
        if not isinstance(result, dict):
            raise RunError(
                f"{where} returned {type(result).__name__}, not a dict of {', '.join(decl.writes)}"
            )
        if set(result) != set(decl.writes):
            missing = sorted(set(decl.writes) - set(result))
            extra = sorted(set(result) - set(decl.writes))
            raise RunError(
                f"{where} broke its contract: "
                + (f"missing {', '.join(missing)}" if missing else "")
                + ("; " if missing and extra else "")
                + (f"undeclared {', '.join(extra)}" if extra else "")
            )
        for port, vtype in decl.writes.items():
            problem = conforms(vtype, result[port])
            if problem:
                raise RunError(f"{where} broke its contract: result '{port}': {problem}")

    def _unwritten(self, exc: KeyError, ctx: Ctx, where: str) -> RunError:
        """The message of a read of a buffer never written; `where` names the reader."""
        missing = exc.args[0] if exc.args else "?"
        empty = [b for b, v in self.inputs.items() if not v]
        return RunError(
            f"t = {ctx.t:.3f} s: {where} reads '{missing}', which was never written"
            + (f" (empty input buffers: {', '.join(empty)})" if empty else "")
        )
