"""A subsystem ready to run, kept apart from the state of any one run.

- `CompiledSubsystem` (`compile_subsystem`, `compiled_system`): conditions compiled to
  closures, blocks wired to getters, block parameters frozen. Built once per system and
  never changed, so every run of a campaign can share it.
- `SubsystemState`: what one run's step reads and the commit writes — memory, input
  buffers, freshness, the active behaviour and its step count.
- `RunStats`: how often each behaviour was selected and stepped.
- `step(compiled, state, t)`: one step of the behaviour loop (see docs/semantics.md), a
  function of the compiled form and the state that writes neither; it returns what it
  wants committed (`StepResult`).
- `commit(state, result)`: applies a step's result to the subsystem's own state.

An input buffer never written holds the `Unwritten` marker: reading a field of it raises
`UnwrittenRead`, which the step turns into a located RunError; no other exception means
"never written".
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from redcube.errors import Location, RunError
from redcube.expr.bound import buffers_tested, compile_predicate, getter, refs_of
from redcube.expr.render import to_unicode
from redcube.runtime.faults import describe, shorten, source_file, user_line, values_text
from redcube.runtime.values import copy_value
from redcube.spec import ir
from redcube.spec.types import ValueType, conforms, write_check

Getter = Callable[[Any], Any]


class UnwrittenRead(Exception):
    """A read of a field of an input buffer that was never written (raised inside a step
    by the buffer's `Unwritten` marker, located once by the step)."""

    def __init__(self, buffer: str, name: str) -> None:
        super().__init__(f"{buffer}.{name}")
        self.buffer, self.name = buffer, name


class Unwritten(Mapping[str, Any]):
    """The value of an input buffer no peer has written yet: a mapping without fields,
    whose `[field]` raises `UnwrittenRead` (and `get` gives the default)."""

    __slots__ = ("buffer",)

    def __init__(self, buffer: str) -> None:
        self.buffer = buffer

    def __getitem__(self, name: str) -> Any:
        raise UnwrittenRead(self.buffer, name)

    def get(self, name: str, default: Any = None) -> Any:
        return default

    def __iter__(self) -> Iterator[str]:
        return iter(())

    def __len__(self) -> int:
        return 0

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Unwritten) and other.buffer == self.buffer

    def __hash__(self) -> int:
        return hash(("unwritten", self.buffer))

    def __repr__(self) -> str:
        return f"Unwritten({self.buffer!r})"


class UnproducedResult(Exception):
    """A read of a block result that no block produced in this step (the block's transition
    function was skipped by its condition)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.name = name


class _Locals(dict[str, Any]):
    """The block results of one step; a result not produced raises UnproducedResult."""

    __slots__ = ()

    def __missing__(self, name: str) -> Any:
        raise UnproducedResult(name)


@dataclass(slots=True)
class Ctx:
    """What conditions and blocks read during one step."""

    memory: Mapping[str, Any]
    inputs: Mapping[str, Mapping[str, Any]]
    fresh: Mapping[str, bool]
    steps: int = 0
    t: float = 0.0
    locals: dict[str, Any] = field(default_factory=_Locals)


@dataclass(slots=True)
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


class _BlockFailed(Exception):
    """A block's inputs read an unwritten buffer or an unproduced result (the block names
    the reader)."""

    def __init__(
        self, cause: UnwrittenRead | UnproducedResult, where: str, location: Location | None
    ) -> None:
        super().__init__(where)
        self.cause = cause
        self.where = where
        self.location = location


class WriteRefused(Exception):
    """A value refused on its way to a field of memory or of an output buffer (raised
    inside a step by the field's checker, located once by the step)."""

    def __init__(self, target: str, name: str, value: Any, problem: str, origin: str) -> None:
        super().__init__(problem)
        self.target, self.name, self.value = target, name, value
        self.problem, self.origin = problem, origin


Checker = Callable[[Any], Any]
"""A field's write check: returns the value when it fits the field, else raises WriteRefused."""

def write_checker(vtype: ValueType, refuse: Checker) -> Checker:
    """The check of every value written to a field of type `vtype`, made once per field.

    A fast path accepts, in a few hundred nanoseconds at most, the common representation
    of each kind (a finite Python float, a float64 array of the declared size whose sum is
    finite, a pinocchio.SE3 equal to itself, which NaN and infinity never are: the type's
    `Kind.write_check` in the registry); anything else goes to `refuse`, which decides with
    `conforms` (so the fast path need only be sound, never complete) and raises when the
    value does not fit.
    """
    return write_check(vtype, refuse)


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


def frozen(value: Any) -> Any:
    """A block parameter as blocks are given it: lists and tuples as tuples, mappings as
    read-only mappings, sets as frozensets, arrays as read-only copies, all the way down;
    so a block cannot change, by changing its parameter, what a later step or run is given
    (what a block does to it raises instead, and the step names the block)."""
    if isinstance(value, (list, tuple)):
        return tuple(frozen(v) for v in value)
    if isinstance(value, Mapping):
        return MappingProxyType({k: frozen(v) for k, v in value.items()})
    if isinstance(value, (set, frozenset)):
        return frozenset(frozen(v) for v in value)
    if isinstance(value, np.ndarray):
        copy = value.copy()
        copy.setflags(write=False)
        return copy
    return value


class _Block:
    __slots__ = ("use", "fn", "args", "outputs", "where", "params", "location")

    def __init__(self, use: ir.BlockUse, behaviour: str, sub: str) -> None:
        if use.fn is None:  # a spec read without load_code names its blocks but holds none
            raise ValueError(f"{sub}.{behaviour}: block '{use.id}' ({use.call}) is not loaded")
        self.use = use
        self.fn: Callable[..., Mapping[str, Any]] = use.fn
        self.params = {name: frozen(value) for name, value in use.params.items()}
        self.args = [(port, getter(ref), ref) for port, ref in use.inputs.items()]
        self.outputs = list(use.outputs.items())
        self.where = f"{sub}.{behaviour}: block '{use.id}' ({use.call})"
        self.location = use.location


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
        self.location = tr.location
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


@dataclass(frozen=True, eq=False)
class CompiledSubsystem:
    """One subsystem's behaviour loop compiled: built once, read by every run, never changed.

    `check_contracts` checks every block's results (`--debug`); the checks of the values
    written to memory and output buffers are always on, and `check_writes` exists only so
    that benchmarks/interpreter.py can measure what they cost."""

    sub: ir.Subsystem
    behaviours: tuple[_Behaviour, ...]
    by_name: Mapping[str, _Behaviour]
    tested: tuple[str, ...]  # the buffers whose new(x) the initial conditions test
    names: tuple[Any, ...]  # the names (refs) the initial conditions read
    check_contracts: bool = False
    check_writes: bool = True

    @property
    def key(self) -> str:
        """The subsystem's key (`ir.Subsystem.key`): how the run names it everywhere."""
        return self.sub.key

    @property
    def where(self) -> str:
        return f"{self.sub.agent}.{self.sub.name}"

    @property
    def period_ms(self) -> int:
        return self.sub.period_ms

    def initial_state(self) -> SubsystemState:
        """The state before a run's first step: memory at its initial values, every input
        buffer unwritten and not fresh, no behaviour active."""
        sub = self.sub
        return SubsystemState(
            memory={n: copy_value(f.init) for n, f in sub.memory.items()},
            inputs={n: Unwritten(n) for n in sub.inputs},
            fresh={n: False for n in sub.inputs},
        )

    def new_stats(self) -> RunStats:
        return RunStats(
            selections={b.name: 0 for b in self.behaviours},
            behaviour_steps={b.name: 0 for b in self.behaviours},
        )


def compile_subsystem(
    sub: ir.Subsystem, *, check_contracts: bool = False, check_writes: bool = True
) -> CompiledSubsystem:
    """`sub` compiled (every block must be loaded: `load_code`)."""
    where = f"{sub.agent}.{sub.name}"
    targets = {"memory": sub.memory, **{n: b.fields for n, b in sub.outputs.items()}}
    behaviours = tuple(_Behaviour(b, where, targets) for b in sub.behaviours.values())
    initials = [b.b.initial for b in behaviours]
    return CompiledSubsystem(
        sub=sub,
        behaviours=behaviours,
        by_name=MappingProxyType({b.name: b for b in behaviours}),
        tested=tuple(sorted({buf for node in initials for buf in buffers_tested(node)})),
        names=tuple({r.dotted: r for node in initials for r in refs_of(node)}.values()),
        check_contracts=check_contracts,
        check_writes=check_writes,
    )


_compiled: dict[tuple[int, bool], Mapping[str, CompiledSubsystem]] = {}


def compiled_system(
    system: ir.System, *, check_contracts: bool = False
) -> Mapping[str, CompiledSubsystem]:
    """Every subsystem of `system` compiled, by key; made once per system (and `--debug`
    setting) and shared by every run of it, as long as the system lives."""
    cache_key = (id(system), check_contracts)
    found = _compiled.get(cache_key)
    if found is None:
        found = MappingProxyType(
            {
                s.key: compile_subsystem(s, check_contracts=check_contracts)
                for s in sorted(system.subsystems(), key=lambda s: s.key)
            }
        )
        _compiled[cache_key] = found
        weakref.finalize(system, _compiled.pop, cache_key, None)
    return found


@dataclass
class SubsystemState:
    """One subsystem's state in one run: what its steps read and its commits write."""

    memory: dict[str, Any]
    inputs: dict[str, Mapping[str, Any]]  # buffer -> its fields, or Unwritten
    fresh: dict[str, bool]
    active: str | None = None  # the active behaviour; None: the next step selects one
    steps: int = 0  # steps made in the active behaviour (the last one's, once it ended)

    def copy(self) -> SubsystemState:
        """An independent copy (poses and arrays copied), for a snapshot."""
        return SubsystemState(
            memory={n: copy_value(v) for n, v in self.memory.items()},
            inputs={
                n: v if isinstance(v, Unwritten) else {f: copy_value(x) for f, x in v.items()}
                for n, v in self.inputs.items()
            },
            fresh=dict(self.fresh),
            active=self.active,
            steps=self.steps,
        )


@dataclass
class RunStats:
    """How many times each behaviour was selected and how many steps it made, in one run."""

    selections: dict[str, int]
    behaviour_steps: dict[str, int]

    def count(self, result: StepResult) -> None:
        if result.selected:
            self.selections[result.behaviour] += 1
        self.behaviour_steps[result.behaviour] += 1

    def copy(self) -> RunStats:
        return RunStats(dict(self.selections), dict(self.behaviour_steps))


# -- the step ----------------------------------------------------------------------------
def step(
    compiled: CompiledSubsystem, state: SubsystemState, t: float, want_atoms: bool = False
) -> StepResult:
    """One step of the behaviour loop at time `t` (s): selection when no behaviour is
    active, the active behaviour's transition functions, its terminal condition. Reads
    `state`, writes nothing: what it wants is in the result, for `commit`. `want_atoms`
    records the atoms of every selection (a trace shows them)."""
    ctx = Ctx(state.memory, state.inputs, state.fresh, state.steps, t)
    selected, conditions, atoms = False, None, None
    if state.active is None:
        behaviour, conditions, atoms = _select(compiled, ctx, want_atoms)
        selected = True
        ctx.steps = 1
    else:
        behaviour = compiled.by_name[state.active]
        ctx.steps = state.steps + 1
    memory = state.memory
    next_memory: dict[str, Any] | None = None
    writes: dict[str, dict[str, Any]] = {}
    for tr in behaviour.transitions:
        values = _transition(compiled, tr, ctx, behaviour)
        if values is None:
            continue
        if tr.target == "memory":
            next_memory = dict(memory) if next_memory is None else next_memory
            next_memory.update(values)
        else:
            writes[tr.target] = values
    ctx.memory = next_memory if next_memory is not None else memory
    ctx.locals = _Locals()
    try:
        ended = bool(behaviour.terminal(ctx))
    except (UnwrittenRead, UnproducedResult) as exc:
        raise _unread(
            exc, ctx, f"{behaviour.where}: its terminal condition", behaviour.b.terminal_location
        ) from None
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


def commit(state: SubsystemState, result: StepResult) -> None:
    """Apply the subsystem's own part of a step: memory, active behaviour, step count,
    consumed freshness. (Output buffers are the peers' part: the interpreter delivers
    them.)"""
    if result.memory is not None:
        state.memory = result.memory
    for name in result.consumed:
        state.fresh[name] = False
    state.steps = result.steps
    state.active = None if result.ended else result.behaviour


def deliver(state: SubsystemState, buffer: str, values: Mapping[str, Any]) -> None:
    """A peer's write arriving in one of the subsystem's input buffers."""
    state.inputs[buffer] = values
    state.fresh[buffer] = True


# -- parts of the step -------------------------------------------------------------------
def _select(
    compiled: CompiledSubsystem, ctx: Ctx, want_atoms: bool
) -> tuple[_Behaviour, dict[str, bool], str | None]:
    behaviours = compiled.behaviours
    try:
        values = {b.name: bool(b.initial(ctx)) for b in behaviours}
    except (UnwrittenRead, UnproducedResult) as exc:
        raise _unread(
            exc, ctx, f"{compiled.where}: an initial condition", compiled.sub.location
        ) from None
    holding = [b for b in behaviours if values[b.name]]
    atoms = _atoms_text(compiled, ctx) if want_atoms or len(holding) != 1 else None
    if len(holding) != 1:
        conds = "; ".join(
            f"{b.name}: {to_unicode(b.b.initial)} = {str(values[b.name]).lower()}"
            for b in behaviours
        )
        what = (
            "no initial condition holds"
            if not holding
            else ("several initial conditions hold (" + ", ".join(b.name for b in holding) + ")")
        )
        raise RunError(
            f"t = {ctx.t:.3f} s: {compiled.where}: {what}: {conds}; atoms: {atoms}",
            compiled.sub.location,
        )
    return holding[0], values, atoms


def _atoms_text(compiled: CompiledSubsystem, ctx: Ctx) -> str:
    """Every atom of the initial conditions with its value now: new(x) and each name read."""
    parts = [f"new({b}) = {str(ctx.fresh[b]).lower()}" for b in compiled.tested]
    for ref in compiled.names:
        try:
            value = getter(ref)(ctx)
        except UnwrittenRead:
            value = "unwritten"
        parts.append(f"{ref.dotted} = {str(value).lower() if isinstance(value, bool) else value}")
    return ", ".join(parts) or "none"


def _transition(
    compiled: CompiledSubsystem, tr: _Transition, ctx: Ctx, behaviour: _Behaviour
) -> dict[str, Any] | None:
    # The hot path of every step: reads go straight to the getters; a read of an unwritten
    # buffer (UnwrittenRead) is turned into a located RunError only when it happens.
    try:
        if tr.when is not None and not tr.when_after and not tr.when(ctx):
            return None
        for block in tr.blocks:
            _call(compiled, block, ctx)
        if tr.when is not None and tr.when_after and not tr.when(ctx):
            return None
        if compiled.check_writes:
            return {f: check(src(ctx)) for f, src, check in tr.assigns}
        return {f: src(ctx) for f, src, _ in tr.assigns}
    except WriteRefused as exc:
        raise _bad_write(exc, ctx, behaviour, tr.location) from None
    except _BlockFailed as exc:
        raise _unread(exc.cause, ctx, exc.where, exc.location) from None
    except (UnwrittenRead, UnproducedResult) as exc:
        raise _unread(
            exc, ctx, f"{behaviour.where}: the transition function to {tr.target}", tr.location
        ) from None


def _bad_write(
    exc: WriteRefused, ctx: Ctx, behaviour: _Behaviour, location: Location | None
) -> RunError:
    """The message of a refused write: when, where, what, which value, and from where."""
    return RunError(
        f"t = {ctx.t:.3f} s: {behaviour.where}: refused to write "
        f"{exc.target}.{exc.name} = {shorten(exc.value)}"
        + (f" ({exc.origin})" if exc.origin else "")
        + f": {exc.problem}",
        location,
    )


def _call(compiled: CompiledSubsystem, block: _Block, ctx: Ctx) -> None:
    try:
        kwargs = {port: get(ctx) for port, get, _ in block.args}
    except (UnwrittenRead, UnproducedResult) as exc:
        raise _BlockFailed(exc, block.where, block.location) from None
    if block.params:
        kwargs.update(block.params)
    try:
        result = block.fn(**kwargs)
    except RunError:
        raise
    except (Exception, SystemExit) as exc:
        raise _raised(block, ctx, kwargs, exc) from None
    if compiled.check_contracts:
        _check_result(block, result, ctx.t)
    loc = ctx.locals
    try:
        for port, local in block.outputs:
            loc[local] = result[port]
    except (KeyError, TypeError):
        _check_result(block, result, ctx.t)
        raise


def _raised(block: _Block, ctx: Ctx, kwargs: dict[str, Any], exc: BaseException) -> RunError:
    line = user_line(exc, [source_file(block.fn) or ""])
    return RunError(
        f"t = {ctx.t:.3f} s: {block.where} raised {describe(exc)}"
        + (f"\n  given: {values_text(kwargs)}" if kwargs else "")
        + (f"\n  at {line}" if line else ""),
        block.location,
    )


def _check_result(block: _Block, result: Any, t: float) -> None:
    """A block's result against its declaration (`--debug`): a dict of exactly the
    declared results, each of its declared type (finite, see `conforms`)."""
    decl = block.use.decl
    assert decl is not None
    where = f"t = {t:.3f} s: {block.where}"
    if not isinstance(result, dict):
        raise RunError(
            f"{where} returned {type(result).__name__}, not a dict of {', '.join(decl.writes)}",
            block.location,
        )
    if set(result) != set(decl.writes):
        missing = sorted(set(decl.writes) - set(result))
        extra = sorted(set(result) - set(decl.writes))
        raise RunError(
            f"{where} broke its contract: "
            + (f"missing {', '.join(missing)}" if missing else "")
            + ("; " if missing and extra else "")
            + (f"undeclared {', '.join(extra)}" if extra else ""),
            block.location,
        )
    for port, vtype in decl.writes.items():
        problem = conforms(vtype, result[port])
        if problem:
            raise RunError(
                f"{where} broke its contract: result '{port}': {problem}", block.location
            )


def _unread(
    exc: UnwrittenRead | UnproducedResult, ctx: Ctx, where: str, location: Location | None
) -> RunError:
    if isinstance(exc, UnwrittenRead):
        return _unwritten(exc, ctx, where, location)
    return RunError(
        f"t = {ctx.t:.3f} s: {where} reads block result '{exc.name}', which no block "
        "produced in this step (its transition function's condition was false)",
        location,
    )


def _unwritten(
    exc: UnwrittenRead, ctx: Ctx, where: str, location: Location | None
) -> RunError:
    """The message of a read of a buffer never written; `where` names the reader."""
    empty = [b for b, v in ctx.inputs.items() if isinstance(v, Unwritten)]
    return RunError(
        f"t = {ctx.t:.3f} s: {where} reads '{exc.name}', which was never written"
        + (f" (empty input buffers: {', '.join(empty)})" if empty else ""),
        location,
    )


class SubsystemRunner:
    """One subsystem's compiled form, its state in a run and the run's statistics together,
    for stepping a subsystem by itself (tests, benchmarks): `step` is `step(compiled,
    state, t)` and writes nothing; `commit` applies the result and counts it."""

    def __init__(
        self,
        sub: ir.Subsystem | CompiledSubsystem,
        *,
        check_contracts: bool = False,
        check_writes: bool = True,
    ) -> None:
        self.compiled = (
            sub
            if isinstance(sub, CompiledSubsystem)
            else compile_subsystem(sub, check_contracts=check_contracts, check_writes=check_writes)
        )
        self.sub = self.compiled.sub
        self.key = self.compiled.key
        self.state = self.compiled.initial_state()
        self.stats = self.compiled.new_stats()
        self.want_atoms = False  # set when tracing: record the atoms of every selection

    @property
    def memory(self) -> Mapping[str, Any]:
        return self.state.memory

    @property
    def inputs(self) -> Mapping[str, Mapping[str, Any]]:
        return self.state.inputs

    @property
    def fresh(self) -> Mapping[str, bool]:
        return self.state.fresh

    @property
    def active(self) -> str | None:
        return self.state.active

    @property
    def steps(self) -> int:
        return self.state.steps

    @property
    def selections(self) -> Mapping[str, int]:
        return self.stats.selections

    @property
    def behaviour_steps(self) -> Mapping[str, int]:
        return self.stats.behaviour_steps

    def step(self, t: float) -> StepResult:
        return step(self.compiled, self.state, t, self.want_atoms)

    def commit(self, result: StepResult) -> None:
        commit(self.state, result)
        self.stats.count(result)

    def deliver(self, buffer: str, values: Mapping[str, Any]) -> None:
        deliver(self.state, buffer, values)
