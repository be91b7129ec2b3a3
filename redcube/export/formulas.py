"""LaTeX for the formal description: symbols, conditions, transition functions.

Every name a subsystem can read gets a symbol: the `symbol` the spec declares for it, or
the name itself in italics. Conditions are rendered by `redcube.expr.render.to_latex` with
that table; transition functions in the seed's form
`[outputs] = {}^{c,e}f_{B}(inputs)`, then each block's formula (its `latex`, or its
signature when it has none), then what each target field is set to.
"""

from __future__ import annotations

from redcube.expr.bound import BUILTINS, Ref
from redcube.expr.parse import Node as Predicate
from redcube.expr.render import to_latex
from redcube.spec import ir
from redcube.spec.types import kind_of


def tex_name(name: str) -> str:
    """A spec name as an italic LaTeX identifier (underscores escaped)."""
    return "\\mathit{" + name.replace("_", "\\_") + "}"


def tex_word(name: str) -> str:
    return "\\mathrm{" + name.replace("_", "\\_") + "}"


def symbols(sub: ir.Subsystem) -> dict[str, str]:
    """Name (memory field, 'buffer.field', buffer, built-in) → LaTeX symbol; a buffer's
    field is written after its buffer's (x_s.temp, not temp: a formula names what it reads)."""
    out: dict[str, str] = {name: tex_name(name) for name in BUILTINS}
    out["t"] = "t"
    for name, f in sub.memory.items():
        out[name] = f.symbol or tex_name(name)
    for bname, buf in (*sub.inputs.items(), *sub.outputs.items()):
        out[bname] = buf.symbol or tex_name(bname)
        for fname, f in buf.fields.items():
            out[f"{bname}.{fname}"] = f"{out[bname]}.{f.symbol or tex_name(fname)}"
    return out


def subsystem_symbol(sub: ir.Subsystem) -> str:
    """The subsystem's symbol; in a system of several agents (where a key is AGENT.NAME)
    qualified by its agent, so two agents' subsystems c are told apart."""
    if sub.key == sub.name:
        return sub.symbol or tex_name(sub.name)
    return f"{tex_name(sub.agent)}.{sub.symbol}" if sub.symbol else tex_name(sub.key)


def condition(node: Predicate, table: dict[str, str]) -> str:
    return to_latex(node, table)


def conditions_formula(sub: ir.Subsystem, b: ir.Behaviour, table: dict[str, str]) -> str:
    """The initial (σ) and terminal (τ) condition, aligned: '{}^{c_1}f^{\\sigma}_{Pick} ≜ …'."""
    rows = []
    for mark, node in (("\\sigma", b.initial), ("\\tau", b.terminal)):
        head = f"{{}}^{{{subsystem_symbol(sub)}}}f^{{{mark}}}_{{{tex_word(b.name)}}}"
        rows.append(f"{head} &\\triangleq {condition(node, table)}")
    return "\\begin{aligned}" + " \\\\ ".join(rows) + "\\end{aligned}"


def function_name(sub: ir.Subsystem, b: ir.Behaviour, tr: ir.Transition) -> str:
    target = subsystem_symbol(sub) if tr.target == "memory" else tex_name(tr.target)
    return f"{{}}^{{{subsystem_symbol(sub)},\\,{target}}}f_{{{tex_word(b.name)}}}"


def ref_symbol(ref: Ref, table: dict[str, str]) -> str:
    if ref.kind == "local":
        return tex_name(ref.name)
    return table.get(ref.dotted, tex_name(ref.dotted))


def source_symbol(source: ir.Source, table: dict[str, str]) -> str:
    if isinstance(source, ir.Constant):
        return constant(source)
    return ref_symbol(source, table)


def constant(c: ir.Constant) -> str:
    """A literal as its type writes it in LaTeX (the registry's `Kind.latex`)."""
    return kind_of(c.vtype).latex(c.value, c.text)


def _producers(b: ir.Behaviour) -> dict[str, ir.BlockUse]:
    return {local: block for tr in b.transitions for block in tr.blocks
            for local in block.outputs.values()}


def transition_inputs(b: ir.Behaviour, tr: ir.Transition) -> list[Ref]:
    """What a transition function reads from memory, buffers and built-ins, in first-use
    order, following block results back to the blocks (of any function) that made them."""
    producers = _producers(b)
    seen: dict[str, Ref] = {}
    visited: set[str] = set()

    def visit(ref: Ref) -> None:
        if ref.kind != "local":
            seen.setdefault(ref.dotted, ref)
            return
        block = producers.get(ref.name)
        if block is not None and block.id not in visited:
            visited.add(block.id)
            for r in block.inputs.values():
                visit(r)

    for block in tr.blocks:
        visited.add(block.id)
        for r in block.inputs.values():
            visit(r)
    for source in tr.assigns.values():
        if isinstance(source, Ref):
            visit(source)
    return list(seen.values())


PER_LINE = 6


def _rows(items: list[str]) -> list[str]:
    return [",\\ ".join(items[i:i + PER_LINE]) for i in range(0, len(items), PER_LINE)] or [""]


def signature_formula(sub: ir.Subsystem, b: ir.Behaviour, tr: ir.Transition,
                      table: dict[str, str]) -> str:
    """'[outputs] = f(inputs)', the seed's first line of every transition function; long
    lists are broken into aligned rows, since display math does not break by itself."""
    fields = sub.memory if tr.target == "memory" else sub.outputs[tr.target].fields
    outs = [fields[name].symbol or tex_name(name) for name in tr.assigns]  # f names the target
    args = [ref_symbol(r, table) for r in transition_inputs(b, tr)]
    name = function_name(sub, b, tr)
    if len(outs) <= PER_LINE and len(args) <= PER_LINE:
        lhs = outs[0] if len(outs) == 1 else "\\left[" + ",\\ ".join(outs) + "\\right]"
        return f"{lhs} = {name}\\left({_rows(args)[0]}\\right)"
    rows = _bracketed(_rows(outs), "\\bigl[", "\\bigr]") if len(outs) > 1 else [f"&{outs[0]}"]
    arg_rows = _bracketed(_rows(args), "\\bigl(", "\\bigr)")
    arg_rows[0] = f"= {name}" + arg_rows[0]
    return "\\begin{aligned}" + " \\\\ ".join(rows + arg_rows) + "\\end{aligned}"


def _bracketed(rows: list[str], opening: str, closing: str) -> list[str]:
    """Rows of a list inside brackets, aligned after the opening one."""
    out = [f"{opening}&{rows[0]}"] + [f"&{r}" for r in rows[1:]]
    out[:-1] = [r + "," for r in out[:-1]]
    out[-1] += closing
    return out


def block_formula(block: ir.BlockUse, table: dict[str, str]) -> str:
    """The block's own formula, or '(results) = name(what it reads)'."""
    if block.latex:
        return block.latex
    outs = [tex_name(local) for local in block.outputs.values()]
    lhs = outs[0] if len(outs) == 1 else "\\left(" + ",\\ ".join(outs) + "\\right)"
    args = ",\\ ".join(ref_symbol(r, table) for r in block.inputs.values())
    return f"{lhs} = {tex_word(block.call.rpartition(':')[2])}\\left({args}\\right)"


def assignments_formula(sub: ir.Subsystem, tr: ir.Transition, table: dict[str, str]) -> str:
    """Each target field set, aligned as in the seed's Idle."""
    fields = sub.memory if tr.target == "memory" else sub.outputs[tr.target].fields
    rows = [f"{fields[name].symbol or tex_name(name)} &= {source_symbol(src, table)}"
            for name, src in tr.assigns.items()]
    return "\\begin{aligned}" + " \\\\ ".join(rows) + "\\end{aligned}"
