"""The formal description's list of instances: which agents and subsystems are written as
instances of a template (`redcube.spec.templates`), and the value of each parameter."""

from __future__ import annotations

from redcube.export.document import Block, Bullets, Heading, Inline, Paragraph, code, text
from redcube.spec import ir


def instance_blocks(system: ir.System) -> list[Block]:
    """A short section after the structure; nothing when the spec has no instances."""
    if not system.instances:
        return []
    out: list[Block] = [
        Heading(3, "", (text("Instances"),)),
        Paragraph((text("These parts are written once, as templates, and instantiated; each "
                        "instance's body is its template's with the values below put in "
                        "(a default is the template's own value) and its patch applied:"),)),
    ]
    items: list[Inline] = []
    for n, instance in enumerate(system.instances):
        if n and system.instances[n - 1].name == instance.name:
            # A template whose body is an instance of another: one part, one item.
            items[-1] = (*items[-1][:-1], text("; its template's body is "),
                         *_item(instance, head=False))
        else:
            items.append(_item(instance))
    out.append(Bullets(tuple(items)))
    return out


def _item(instance: ir.Instance, head: bool = True) -> Inline:
    what = (text(f"an instance of the {instance.kind} template "), code(instance.template),
            text(f" (defined at line {instance.template_location.line} of "),
            code(instance.template_location.file.rsplit("/", 1)[-1]), text(")"))
    if head:
        what = (code(instance.name), text(": "), *what)
    values: list = [text("; it has no parameters")] if not instance.values else [text("; ")]
    for n, (name, value, given) in enumerate(instance.values):
        if n:
            values.append(text(", "))
        values += [code(name), text(" = "), code(value)]
        if not given:
            values.append(text(" (default)"))
    if instance.patched:
        values.append(text("; its patch changes "))
        for n, (path, how) in enumerate(instance.patched):
            if n:
                values.append(text(", "))
            values += [code(path), text(f" ({how})")]
    return (*what, *values, text("."))
