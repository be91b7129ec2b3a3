"""Loading a spec file: YAML with positions → pydantic models → built and checked System."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec import ir
from redcube.spec.build import Builder
from redcube.spec.check import check_system
from redcube.spec.devparams import bind_device_params
from redcube.spec.model import SpecModel
from redcube.spec.source import LocatedDoc, load_yaml, validate_model
from redcube.spec.templates import ExpandedDoc, expand, unfold


@dataclass
class CheckResult:
    """Everything `validate` reports about one file.

    `system` is the built System — partial (the parts that built) when there are errors, so
    diagrams can still be drawn; None when the file could not even be parsed.
    """

    file: str
    system: ir.System | None
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    @property
    def ok(self) -> bool:
        return not self.errors


def check_spec(path: str | Path, *, load_code: bool = False) -> CheckResult:
    """Load, build and check a spec; user mistakes become diagnostics, never exceptions.

    No code of the user's runs unless `load_code`: blocks and plants in files beside the
    spec are read from their source. Running a spec needs `load_code` (as `load_spec`).
    """
    name = str(path)
    try:
        doc = load_yaml(path)
        if not isinstance(doc.data, dict):
            kind = type(doc.data).__name__
            raise SpecError(
                [
                    Diagnostic(
                        Location(name, 1, 1),
                        f"a spec is a mapping of keys, not a {kind}",
                        hint="start with 'redcube: 1', 'name:', 'agents:'",
                    )
                ]
            )
    except SpecError as exc:
        return CheckResult(name, None, sorted_diagnostics(exc.diagnostics))
    return check_doc(doc, load_code=load_code)


def check_doc(doc: LocatedDoc, *, load_code: bool = False) -> CheckResult:
    """Build and check a spec already read (a file, or an overridden variant of one)."""
    try:
        doc = expand(doc)  # templates and instances (redcube.spec.templates)
        doc = bind_device_params(doc)  # {device_param: ...} (redcube.spec.devparams)
        model = validate_model(SpecModel, doc)
    except SpecError as exc:
        return CheckResult(doc.file, None, sorted_diagnostics(unfold(exc.diagnostics)))
    builder = Builder(model, doc, load_code=load_code)
    system = builder.build()
    diagnostics = list(builder.diagnostics)
    if isinstance(doc, ExpandedDoc):
        diagnostics += doc.warnings
        system = dataclasses.replace(system, instances=doc.instances)
    if not any(d.severity == "error" for d in diagnostics):
        more, facts = check_system(system)
        diagnostics += more
        system = dataclasses.replace(system, facts=tuple(facts))
    return CheckResult(doc.file, system, sorted_diagnostics(unfold(diagnostics)))


def load_spec(path: str | Path) -> ir.System:
    """The checked System of a valid spec, with its code loaded to run; SpecError (with
    every diagnostic) otherwise."""
    result = check_spec(path, load_code=True)
    if not result.ok or result.system is None:
        raise SpecError(result.diagnostics)
    return result.system


def sorted_diagnostics(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    unique = list(dict.fromkeys(diagnostics))
    return sorted(unique, key=lambda d: (d.location.file, d.location.line, d.location.col))
