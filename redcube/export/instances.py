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
    out.append(Bullets(tuple(_item(i) for i in system.instances)))
    return out


def _item(instance: ir.Instance) -> Inline:
    head = (code(instance.name), text(f": an instance of the {instance.kind} template "),
            code(instance.template),
            text(f" (defined at line {instance.template_location.line} of "),
            code(instance.template_location.file.rsplit("/", 1)[-1]), text(")"))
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
    return (*head, *values, text("."))
