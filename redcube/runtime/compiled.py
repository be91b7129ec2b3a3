"""A subsystem ready to run: conditions compiled to closures, blocks wired to getters.

`SubsystemRunner.step` makes one step of the behaviour loop (see docs/semantics.md) and
returns what it wants committed; it never writes shared state itself.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from redcube.errors import RunError
from redcube.expr.bound import buffers_tested, compile_predicate, getter, refs_of
from redcube.expr.render import to_unicode
from redcube.runtime.values import copy_value
from redcube.spec import ir
from redcube.spec.types import conforms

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


class _Block:
    __slots__ = ("use", "fn", "args", "outputs", "where", "params")

    def __init__(self, use: ir.BlockUse, behaviour: str, sub: str) -> None:
        self.use = use
        self.fn = use.fn
        self.params = dict(use.params)
        self.args = [(port, getter(ref), ref) for port, ref in use.inputs.items()]
        self.outputs = list(use.outputs.items())
        self.where = f"block '{use.id}' ({use.call}) of {sub}.{behaviour}"


class _Transition:
    def __init__(self, tr: ir.Transition, behaviour: str, sub: str) -> None:
        self.tr = tr
        self.target = tr.target
        self.blocks = [_Block(b, behaviour, sub) for b in tr.blocks]
        own = {local for b in tr.blocks for local in b.outputs.values()}
        self.when = compile_predicate(tr.when) if tr.when is not None else None
        self.when_after = tr.when is not None and any(
            r.kind == "local" and r.name in own for r in refs_of(tr.when)
        )
        self.assigns = [(f, _source(s)) for f, s in tr.assigns.items()]


def _source(source: ir.Source) -> Getter:
    if isinstance(source, ir.Constant):
        value = source.value
        return lambda ctx: copy_value(value)
    return getter(source)


class _Behaviour:
    def __init__(self, b: ir.Behaviour, sub: str) -> None:
        self.b = b
        self.name = b.name
        self.initial = compile_predicate(b.initial)
        self.terminal = compile_predicate(b.terminal)
        self.transitions = [_Transition(t, b.name, sub) for t in b.transitions]
        self.consumes = tuple(sorted(b.reads_buffers()))


class SubsystemRunner:
    """Runs one subsystem's behaviour loop over its own state."""

    def __init__(self, sub: ir.Subsystem, *, check_contracts: bool = False) -> None:
        self.sub = sub
        self.name = sub.name
        self.period_ms = sub.period_ms
        self.check = check_contracts
        self.behaviours = [_Behaviour(b, sub.name) for b in sub.behaviours.values()]
        self.targets = {"memory": sub.memory, **{n: b.fields for n, b in sub.outputs.items()}}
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
            raise self._unwritten(exc, behaviour.name, "its terminal condition") from None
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
            raise self._unwritten(exc, "(selection)", "an initial condition") from None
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
            raise RunError(f"{self.name} at t = {ctx.t:.3f} s: {what}: {conds}; atoms: {atoms}")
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
            values = {f: src(ctx) for f, src in tr.assigns}
        except _Unwritten as exc:
            raise self._unwritten(exc.key, behaviour.name, exc.where) from None
        except KeyError as exc:
            raise self._unwritten(
                exc, behaviour.name, f"the transition function to {tr.target}"
            ) from None
        if self.check:
            self._check_assigns(tr, values, behaviour.name)
        return values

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
        except Exception as exc:
            raise RunError(f"{block.where} raised {type(exc).__name__}: {exc}") from exc
        if self.check:
            self._check_result(block, result)
        loc = ctx.locals
        try:
            for port, local in block.outputs:
                loc[local] = result[port]
        except (KeyError, TypeError):
            self._check_result(block, result)
            raise

    def _check_result(self, block: _Block, result: Any) -> None:
        decl = block.use.decl
        assert decl is not None
        if not isinstance(result, dict):
            raise RunError(
                f"{block.where} returned {type(result).__name__}, not a dict of "
                f"{', '.join(decl.writes)}"
            )
        if set(result) != set(decl.writes):
            missing = sorted(set(decl.writes) - set(result))
            extra = sorted(set(result) - set(decl.writes))
            raise RunError(
                f"{block.where} broke its contract: "
                + (f"missing {', '.join(missing)}" if missing else "")
                + ("; " if missing and extra else "")
                + (f"undeclared {', '.join(extra)}" if extra else "")
            )
        for port, vtype in decl.writes.items():
            problem = conforms(vtype, result[port])
            if problem:
                raise RunError(f"{block.where} broke its contract: result '{port}': {problem}")

    def _check_assigns(self, tr: _Transition, values: dict[str, Any], behaviour: str) -> None:
        fields = self.targets[tr.target]
        for name, value in values.items():
            problem = conforms(fields[name].vtype, value)
            if problem:
                raise RunError(f"{self.name}.{behaviour}: {tr.target}.{name}: {problem}")

    def _unwritten(self, exc: KeyError, behaviour: str, what: str) -> RunError:
        missing = exc.args[0] if exc.args else "?"
        empty = [b for b, v in self.inputs.items() if not v]
        return RunError(
            f"{self.name}.{behaviour}: {what} reads '{missing}', which was never written"
            + (f" (empty input buffers: {', '.join(empty)})" if empty else "")
        )
