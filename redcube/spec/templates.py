"""Templates and instances: an agent or a subsystem written once and instantiated many times.

A pre-pass on the located YAML document, before the pydantic models see it. The spec's
`templates:` section defines each template: its parameters (`params:`, each with a type or
a default, and a meaning) and its body (`agent:` or `subsystem:`, and the `devices:` every
instance declares), or names a template of another file (`file:`, `template:`). An agent
or a subsystem written `{instance_of: NAME, with: {PARAM: VALUE, ...}}` is replaced by the
template's body, in which a value written `${PARAM}` becomes the parameter's value with its
type, and `${PARAM}` inside a longer text becomes the value's text. Mapping keys are
substituted too, so an instance can name its own subsystems and devices.

The expansion is pure data: no code runs, substituted values are not read again for
`${...}` (so it always ends), and it is bounded (MAX_INSTANCES, MAX_EXPANDED_NODES,
MAX_INSTANCE_DEPTH, MAX_TEMPLATE_FILES, MAX_PARAMS). Every node of an expanded body keeps
the place of its definition, as an `InstanceLocation` that also names the instance;
`unfold` turns that into the plain place plus "in instance NAME (file:line:col)" in the
message, once every diagnostic is known.
"""

from __future__ import annotations

import copy
import json
import os
import re
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from redcube.errors import Diagnostic, Location, SpecError
from redcube.spec import ir
from redcube.spec.model import IDENT, AgentModel, Ident, SpecModel, SubsystemModel, _Strict
from redcube.spec.source import LocatedDoc, did_you_mean, load_yaml
from redcube.spec.types import pose_from_yaml

MAX_INSTANCES = 256
"""Instances in one spec, agents and subsystems together (nested ones included)."""
MAX_EXPANDED_NODES = 50_000
"""Nodes of the spec once its instances are expanded (the same bound as the file's own)."""
MAX_EXPANDED_CHARS = 10_000_000
"""Characters of the texts of the expanded instances (a long value put in many places)."""
MAX_INSTANCE_DEPTH = 8
"""Instances inside template bodies nested deeper than this are refused."""
MAX_TEMPLATE_FILES = 16
"""Files read for their templates, the spec itself not counted."""
MAX_PARAMS = 64
"""Parameters of one template."""

ParamType = Literal["name", "text", "number", "int", "bool", "pose", "list", "mapping", "any"]
PARAM_TYPES: tuple[str, ...] = typing.get_args(ParamType)
Path_ = tuple[str | int, ...]
_WHOLE = re.compile(r"^\$\{([^{}]*)\}$")
_PLACE = re.compile(r"\$\$\{|\$\{([^{}]*)\}")
_IDENT = re.compile(IDENT)
_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")
_TEMPLATE_KEYS = ("meaning", "params", "agent", "subsystem", "devices", "file", "template")
_PARAM_KEYS = ("type", "default", "meaning")
_INSTANCE_KEYS = ("instance_of", "with", "meaning", "patch")


@dataclass(frozen=True, order=True)
class InstanceLocation(Location):
    """A place in a template's definition, reached through an instance (`via` says which)."""

    via: str = ""


def plain(location: Location) -> Location:
    return Location(location.file, location.line, location.col)


def unfold(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics with plain locations; what an InstanceLocation adds goes into the message."""
    out = []
    for d in diagnostics:
        if isinstance(d.location, InstanceLocation) and d.location.via:
            d = Diagnostic(plain(d.location), f"{d.message} ({d.location.via})", d.severity,
                           d.hint)
        out.append(d)
    return out


# -- the schema of the source format -------------------------------------------------------


class ParamModel(_Strict):
    """A template's parameter (the expansion checks these; the model gives the schema)."""

    type: ParamType | None = Field(
        None, description="the value's type; taken from the default when omitted"
    )
    default: Any = Field(None, description="the value when an instance gives none")
    meaning: str = Field(description="what the parameter sets, in words")


class TemplateModel(_Strict):
    """A template: parameters and a body, or a template of another file."""

    meaning: str | None = None
    params: dict[Ident, ParamModel] = Field(default_factory=dict)
    agent: dict[str, Any] | None = Field(None, description="an agent's body, with ${PARAM}s")
    subsystem: dict[str, Any] | None = Field(None, description="a subsystem's body")
    devices: dict[str, Any] | None = Field(None, description="devices each instance declares")
    file: str | None = Field(None, description="take the template from this file")
    template: Ident | None = Field(None, description="its name there (default: the same)")


class InstanceModel(_Strict):
    """An agent or subsystem that is an instance of a template."""

    instance_of: Ident = Field(description="the template")
    with_: dict[Ident, Any] = Field(default_factory=dict, alias="with",
                                    description="parameter -> value")
    meaning: str | None = None
    patch: dict[str, Any] | None = Field(
        None, description="changes to the body: a mapping merges, a value replaces, null removes"
    )


class SourceAgentModel(AgentModel):
    subsystems: dict[Ident, SubsystemModel | InstanceModel] = Field(  # type: ignore[assignment]
        min_length=1
    )


class SourceSpecModel(SpecModel):
    """The spec as written: SpecModel, with templates and instances (for the JSON Schema)."""

    templates: dict[Ident, TemplateModel] = Field(
        default_factory=dict, description="agents and subsystems written once"
    )
    agents: dict[Ident, SourceAgentModel | InstanceModel] = Field(  # type: ignore[assignment]
        min_length=1
    )


_HAS_PLACE = {"type": "string", "pattern": r"\$\{[A-Za-z_][A-Za-z0-9_]*\}"}
_SCHEMA_MAPS = ("properties", "patternProperties", "$defs")
_SCHEMA_ONE = ("items", "additionalProperties", "not")
_SCHEMA_LISTS = ("anyOf", "oneOf", "allOf", "prefixItems")


def source_schema() -> dict[str, Any]:
    """The JSON Schema of the spec as written: SpecModel's, with templates and instances.

    A template's body is checked as the agent, subsystem or devices it stands for, except
    that any value may be a text holding a `${PARAM}`, and a mapping's keys may too."""
    schema = SourceSpecModel.model_json_schema(by_alias=True)
    defs = schema["$defs"]
    defs["DeviceParam"] = _DEVICE_PARAM
    field = defs["FieldModel"]["properties"]
    size = field["size"]  # or a device parameter's length
    field["size"] = {"anyOf": [size, {"$ref": "#/$defs/DeviceParam"}]}
    # an initial value is any value, a device parameter's among them (said for editors)
    field["init"] = {**field["init"], "anyOf": [{"$ref": "#/$defs/DeviceParam"}, {}]}
    for name in list(defs):
        defs[f"Templated{name}"] = _templated(defs[name])
    body = defs["TemplateModel"]["properties"]
    body["agent"]["anyOf"][0] = {"anyOf": [{"$ref": "#/$defs/TemplatedSourceAgentModel"},
                                           {"$ref": "#/$defs/TemplatedInstanceModel"}]}
    body["subsystem"]["anyOf"][0] = {"anyOf": [{"$ref": "#/$defs/TemplatedSubsystemModel"},
                                               {"$ref": "#/$defs/TemplatedInstanceModel"}]}
    body["devices"]["anyOf"][0] = {"type": "object", "additionalProperties": {
        "$ref": "#/$defs/TemplatedDeviceModel"}}
    return schema


_DEVICE_PARAM = {
    "type": "object",
    "properties": {
        "device_param": {
            "type": "string",
            "pattern": r"^[^.]+(\.[^.]+)*$",
            "description": "NAME or NAME.KEY...: a parameter of the device the subsystem (or "
            "the device's channel) is connected to; DEVICE.NAME...: of a device of the "
            "subsystem's own agent (in an instance, the device it binds for the template's)",
        }
    },
    "required": ["device_param"],
    "additionalProperties": False,
    "description": "a device parameter's value (redcube.spec.devparams)",
}


def _templated(node: Any) -> Any:
    """A schema node that also takes a text with a `${PARAM}`, its references templated and
    its key patterns dropped (a key may be `${NAME}`), recursively."""
    if not isinstance(node, dict):
        return node
    out: dict[str, Any] = {}
    for key, value in node.items():
        if key in _SCHEMA_MAPS:
            out[key] = {k: _templated(v) for k, v in value.items()}
        elif key in _SCHEMA_ONE:
            out[key] = _templated(value)
        elif key in _SCHEMA_LISTS:
            out[key] = [_templated(v) for v in value]
        elif key == "$ref":
            out[key] = value.replace("#/$defs/", "#/$defs/Templated")
        else:
            out[key] = value
    patterns = out.pop("patternProperties", None)
    if patterns and len(patterns) == 1 and "additionalProperties" not in out:
        out["additionalProperties"] = next(iter(patterns.values()))
    elif patterns:
        out["patternProperties"] = patterns
    if any(k in node for k in ("type", "$ref", "enum", "const", "anyOf")):
        return {"anyOf": [out, _HAS_PLACE]}
    return out


# -- reading templates ---------------------------------------------------------------------


@dataclass
class _Src:
    """Where a piece of data stands: the location tables it was read with, and its path."""

    keys: Mapping[Path_, Location]
    values: Mapping[Path_, Location]
    path: Path_
    file: str

    def value(self, rel: Path_ = ()) -> Location:
        path = self.path + rel
        while True:
            if path in self.values:
                return self.values[path]
            if not path:
                return Location(self.file, 1, 1)
            path = path[:-1]

    def key(self, rel: Path_ = ()) -> Location:
        path = self.path + rel
        return self.keys.get(path) or self.value(rel)

    def at(self, *rel: str | int) -> _Src:
        return _Src(self.keys, self.values, self.path + rel, self.file)


@dataclass
class _Param:
    name: str
    type: str | None
    has_default: bool
    default: Any
    src: _Src  # the default's place
    meaning: str = ""


@dataclass
class _Template:
    name: str
    kind: str  # "agent" | "subsystem"
    params: dict[str, _Param]
    body: Any
    body_src: _Src
    devices: dict[str, Any] | None
    devices_src: _Src | None
    where: Location  # the template's name in its file
    namespace: dict[str, _Template] = field(repr=False, default_factory=dict)


@dataclass
class ExpandedDoc(LocatedDoc):
    """A document with its instances expanded, and what each instance set."""

    instances: tuple[ir.Instance, ...] = ()
    warnings: tuple[Diagnostic, ...] = ()
    written: Mapping[Path_, tuple[str, str, tuple[tuple[int, int, int, int], ...]]] = field(
        default_factory=dict
    )
    """For a text that had values put in: (the text, as written, the spans replaced)."""
    device_names: Mapping[Path_, Mapping[str, str | None]] = field(default_factory=dict)
    """Per instance (its path), what its template's devices are in the instance: a device
    the template's buffers name, to the one the instance's buffers name there instead (None:
    to several). `{device_param: DEVICE.NAME}` written in the template reads the instance's
    device (redcube.spec.devparams)."""

    def as_written(self, path: Sequence[str | int], col: int, text: str) -> tuple[int, str]:
        """Column `col` of the text at `path` in the text as the template writes it (a column
        inside a value put in is the column of its `${`)."""
        found = self.written.get(tuple(path))
        if found is None or found[0] != text:
            return col, text
        _, original, spans = found
        shift = 0
        for start, end, o_start, o_end in spans:
            if col < start:
                break
            if col < end:
                return o_start, original
            shift = o_end - end
        return col + shift, original


class _Reader:
    """Reads the templates of the spec and of the files it imports them from."""

    def __init__(self, root: Path | None) -> None:
        self.root = root
        self.errors: list[Diagnostic] = []
        self.files: dict[Path, dict[str, _Template] | None] = {}
        self.texts: dict[str, str] = {}

    def error(self, where: Location, message: str, hint: str | None = None) -> None:
        self.errors.append(Diagnostic(where, message, hint=hint))

    def namespace(self, doc: LocatedDoc, chain: tuple[Path, ...]) -> dict[str, _Template]:
        """The templates a document defines or imports (empty when it has none)."""
        data = doc.data if isinstance(doc.data, dict) else {}
        section = data.get("templates")
        src = _Src(doc.key_locations, doc.value_locations, ("templates",), doc.file)
        names: dict[str, _Template] = {}
        if section is None:
            return names
        if not isinstance(section, dict):
            self.error(src.value(), "templates: expected a mapping of template names",
                       hint="templates: {NAME: {params: ..., agent: ...}}")
            return names
        for name, raw in section.items():
            where = src.key((name,))
            if not _IDENT.match(name):
                self.error(where, f"'{name[:60]}' is not a name: letters, digits and _, "
                                  "not starting with a digit")
                continue
            if not isinstance(raw, dict):
                self.error(src.value((name,)), f"template '{name}': expected a mapping",
                           hint="give 'params' and 'agent' (or 'subsystem'), or 'file'")
                continue
            template = self.template(name, raw, src.at(name), where, doc, chain)
            if template is not None:
                names[name] = template
        for t in names.values():
            if not t.namespace:
                t.namespace = names
        return names

    def template(self, name: str, raw: dict[str, Any], src: _Src, where: Location,
                 doc: LocatedDoc, chain: tuple[Path, ...]) -> _Template | None:
        ok = True
        for key in raw:
            if key not in _TEMPLATE_KEYS:
                self.error(src.key((key,)), f"unknown key '{key}' in template '{name}'",
                           hint=did_you_mean(key, _TEMPLATE_KEYS)
                           or f"allowed keys: {', '.join(_TEMPLATE_KEYS)}")
                ok = False
        if "file" in raw:
            extra = [k for k in ("params", "agent", "subsystem", "devices") if k in raw]
            if extra:
                self.error(src.key((extra[0],)),
                           f"template '{name}' comes from a file; '{extra[0]}' is not used",
                           hint="a template taken from a file is used as it is defined there")
                return None
            return self.imported(name, raw, src, doc, chain) if ok else None
        kinds = [k for k in ("agent", "subsystem") if k in raw]
        if len(kinds) != 1:
            self.error(src.key(tuple(kinds[1:2])) if len(kinds) > 1 else where,
                       f"template '{name}' has " + ("both 'agent' and 'subsystem'" if kinds
                                                    else "no body"),
                       hint="give exactly one of 'agent' and 'subsystem' (or 'file')")
            return None
        kind = kinds[0]
        body = raw[kind]
        if not isinstance(body, dict):
            self.error(src.value((kind,)), f"template '{name}': '{kind}' must be a mapping")
            return None
        devices = raw.get("devices")
        if devices is not None and not isinstance(devices, dict):
            self.error(src.value(("devices",)), f"template '{name}': 'devices' must be a mapping")
            return None
        if "meaning" in raw and not isinstance(raw["meaning"], str):
            self.error(src.value(("meaning",)), "meaning: expected text")
            ok = False
        params = self.params(name, raw.get("params", {}), src.at("params"))
        if params is None or not ok:
            return None
        used: set[str] = set()
        self.scan(body, src.at(kind), params, used)
        if devices is not None:
            self.scan(devices, src.at("devices"), params, used)
        for p in params.values():
            if p.name not in used:
                self.errors.append(Diagnostic(
                    src.key(("params", p.name)), f"parameter '{p.name}' of template "
                    f"'{name}' is never used", "warning",
                    f"write ${{{p.name}}} where its value goes, or remove it"))
        return _Template(name, kind, params, body, src.at(kind), devices,
                         src.at("devices") if devices is not None else None, where)

    def params(self, name: str, raw: Any, src: _Src) -> dict[str, _Param] | None:
        if not isinstance(raw, dict):
            self.error(src.value(), f"template '{name}': 'params' must be a mapping",
                       hint="params: {NAME: {type: ..., default: ..., meaning: ...}}")
            return None
        if len(raw) > MAX_PARAMS:
            self.error(src.value(), f"template '{name}' has {len(raw)} parameters, more than "
                                    f"the limit of {MAX_PARAMS}")
            return None
        out: dict[str, _Param] = {}
        for pname, spec in raw.items():
            psrc = src.at(pname)
            if not _IDENT.match(pname):
                self.error(psrc.key(), f"'{pname[:60]}' is not a name: letters, digits and _, "
                                       "not starting with a digit")
                continue
            if not isinstance(spec, dict):
                self.error(psrc.value(), f"parameter '{pname}': expected a mapping",
                           hint=f"{pname}: {{type: name, meaning: ...}}")
                continue
            bad = [k for k in spec if k not in _PARAM_KEYS]
            if bad:
                self.error(psrc.key((bad[0],)), f"unknown key '{bad[0]}' in parameter '{pname}'",
                           hint=did_you_mean(bad[0], _PARAM_KEYS)
                           or f"allowed keys: {', '.join(_PARAM_KEYS)}")
                continue
            if not isinstance(spec.get("meaning"), str):
                self.error(psrc.value(("meaning",)) if "meaning" in spec else psrc.key(),
                           f"parameter '{pname}' needs a 'meaning' (text)",
                           hint="say in words what the parameter sets")
                continue
            kind = spec.get("type")
            if kind is not None and kind not in PARAM_TYPES:
                self.error(psrc.value(("type",)), f"unknown parameter type '{str(kind)[:40]}'",
                           hint=did_you_mean(str(kind), PARAM_TYPES)
                           or f"the types: {', '.join(PARAM_TYPES)}")
                continue
            has_default = "default" in spec
            if kind is None and not has_default:
                self.error(psrc.key(), f"parameter '{pname}' has neither a type nor a default",
                           hint="give 'type' (an instance must then set it) or 'default'")
                continue
            if kind is None:
                kind = _type_of(spec["default"])
            param = _Param(pname, kind, has_default, spec.get("default"), psrc.at("default"),
                           spec["meaning"])
            if has_default:
                problem = conforms(kind, spec["default"])
                if problem is not None:
                    self.error(psrc.value(("default",)), f"default of '{pname}': {problem}")
                    continue
            out[pname] = param
        return out if len(out) == len(raw) else None

    def scan(self, value: Any, src: _Src, params: dict[str, _Param], used: set[str],
             rel: Path_ = ()) -> None:
        """Every ${...} of a body names a parameter (checked once per template)."""
        if isinstance(value, dict):
            for k, v in value.items():
                self.scan_text(k, src.key(rel + (k,)), params, used)
                self.scan(v, src, params, used, rel + (k,))
        elif isinstance(value, list):
            for i, v in enumerate(value):
                self.scan(v, src, params, used, rel + (i,))
        elif isinstance(value, str):
            self.scan_text(value, src.value(rel), params, used)

    def scan_text(self, text: str, where: Location, params: dict[str, _Param],
                  used: set[str]) -> None:
        for m in _PLACE.finditer(text):
            if m.group(0) == "$${":
                continue
            name = m.group(1)
            if not _IDENT.match(name):
                self.error(where, f"'${{{name[:40]}}}' does not name a parameter",
                           hint="write ${NAME}, or $${ for a literal ${")
            elif name not in params:
                self.error(where, f"'${{{name}}}' names no parameter of the template",
                           hint=did_you_mean(name, params)
                           or (f"the parameters: {', '.join(params)}" if params
                               else "declare it under 'params'"))
            else:
                used.add(name)

    def imported(self, name: str, raw: dict[str, Any], src: _Src, doc: LocatedDoc,
                 chain: tuple[Path, ...]) -> _Template | None:
        text = raw["file"]
        if not isinstance(text, str):
            self.error(src.value(("file",)), "file: expected the name of a .yaml file")
            return None
        wanted = raw.get("template", name)
        if not isinstance(wanted, str):
            self.error(src.value(("template",)), "template: expected a template's name")
            return None
        path = self.resolve(text, src.value(("file",)), doc)
        if path is None:
            return None
        if path in chain:
            self.error(src.value(("file",)), f"template file '{text}' takes its templates "
                       "from itself", hint="a file may not import templates in a cycle")
            return None
        if len(chain) > MAX_INSTANCE_DEPTH:
            self.error(src.value(("file",)), f"template files nested more than "
                                             f"{MAX_INSTANCE_DEPTH} deep")
            return None
        if path not in self.files:
            if len(self.files) >= MAX_TEMPLATE_FILES:
                self.error(src.value(("file",)), f"more than {MAX_TEMPLATE_FILES} template "
                                                 "files read")
                return None
            self.files[path] = None
            shown = Path(os.path.normpath(Path(doc.file).parent / text))  # as the user wrote it
            try:
                other = load_yaml(shown if shown.resolve() == path else path, what="template")
            except SpecError as exc:
                self.errors += exc.diagnostics
                return None
            self.texts[other.file] = other.text
            self.files[path] = self.namespace(other, chain + (path,))
        there = self.files[path]
        if there is None:  # being read (a cycle) or unreadable
            self.error(src.value(("file",)), f"template file '{text}' takes its templates "
                       "from itself", hint="a file may not import templates in a cycle")
            return None
        if wanted not in there:
            self.error(src.value(("template",)) if "template" in raw else src.value(("file",)),
                       f"'{text}' defines no template '{wanted}'",
                       hint=did_you_mean(wanted, there)
                       or (f"it defines: {', '.join(there)}" if there else "it has no templates"))
            return None
        return there[wanted]

    def resolve(self, text: str, where: Location, doc: LocatedDoc) -> Path | None:
        """A template file: a .yaml file in the spec's folder or below it (like a scenario)."""
        if not text.endswith((".yaml", ".yml")):
            self.error(where, f"template file '{text[:80]}' is not a .yaml file")
            return None
        base = Path(doc.file).parent if not doc.file.startswith("<") else Path.cwd()
        root = (self.root or Path.cwd()).resolve()
        try:
            path = (base / text).resolve()
            inside = path.is_relative_to(root)
            found = inside and path.is_file()
        except (OSError, ValueError, RuntimeError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            self.error(where, f"template path is not usable: {reason[:200]}")
            return None
        if not inside:
            self.error(where, "a template file must lie in the spec's folder or below it",
                       hint="a spec cannot make redcube read any other file")
            return None
        if not found:
            self.error(where, f"template file '{text[:80]}' not found", hint=f"looked for {path}")
            return None
        return path


def _type_of(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "text"
    if isinstance(value, list):
        return "list"
    if isinstance(value, dict):
        return "mapping"
    return "any"


def conforms(kind: str, value: Any) -> str | None:
    """Why `value` is not of the parameter type `kind`, or None."""
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    ok = {
        "name": isinstance(value, str) and bool(_IDENT.match(value)),
        "text": isinstance(value, str),
        "number": number,
        "int": isinstance(value, int) and not isinstance(value, bool),
        "bool": isinstance(value, bool),
        "list": isinstance(value, list),
        "mapping": isinstance(value, dict),
        "any": value is not None,
    }
    if kind == "pose":
        try:
            pose_from_yaml(value)
        except (ValueError, TypeError) as exc:
            return f"not a pose: {exc}"
        return None
    if ok[kind]:
        return None
    words = {
        "name": "a name (letters, digits and _, not starting with a digit)",
        "text": "text",
        "number": "a number",
        "int": "a whole number",
        "bool": "true or false",
        "list": "a list",
        "mapping": "a mapping",
        "any": "a value",
    }
    return f"expected {words[kind]}, got {_shown(value)}"


def _shown(value: Any) -> str:
    if value is None:
        return "nothing (null)"
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- expanding -----------------------------------------------------------------------------


class _TooBig(Exception):
    pass


@dataclass
class _Ctx:
    """One instance being expanded."""

    name: str
    template: _Template
    via: str
    args: dict[str, tuple[Any, _Src, bool]]  # param -> (value, where it is written, given)


class _Expander:
    def __init__(self, doc: LocatedDoc, reader: _Reader) -> None:
        self.doc = doc
        self.reader = reader
        self.errors = reader.errors
        self.keys: dict[Path_, Location] = {}
        self.values: dict[Path_, Location] = {}
        self.nodes = 0
        self.chars = 0
        self.count = 0
        self.instances: list[ir.Instance] = []
        self.devices: dict[str, Any] = {}
        self.current: Location | None = None  # the instance being expanded
        self.written: dict[Path_, tuple[str, str, tuple[tuple[int, int, int, int], ...]]] = {}
        self.device_names: dict[Path_, dict[str, str | None]] = {}

    def error(self, where: Location, message: str, hint: str | None = None) -> None:
        self.errors.append(Diagnostic(where, message, hint=hint))

    def out_src(self, path: Path_) -> _Src:
        return _Src(self.keys, self.values, path, self.doc.file)

    # the whole document
    def run(self, namespace: dict[str, _Template]) -> dict[str, Any]:
        data = self.doc.data
        for path, loc in self.doc.key_locations.items():
            if path[:1] != ("templates",):
                self.keys[path] = loc
        for path, loc in self.doc.value_locations.items():
            if path[:1] != ("templates",):
                self.values[path] = loc
        out = {k: v for k, v in data.items() if k != "templates"}
        agents = out.get("agents")
        if not isinstance(agents, dict):
            return out
        self.devices = dict(out.get("devices") or {}) if isinstance(out.get("devices"),
                                                                    dict) else {}
        new_agents: dict[str, Any] = {}
        for name, agent in agents.items():
            path = ("agents", name)
            if _is_instance(agent):
                new_agents[name] = self.instance(name, agent, self.out_src(path), path,
                                                 namespace, "agent", ())
            else:
                new_agents[name] = self.subsystems_of(name, agent, path, namespace, ())
        out["agents"] = new_agents
        if self.devices or "devices" in out:
            out["devices"] = self.devices
        self.prune(out)
        return out

    def prune(self, data: dict[str, Any]) -> None:
        """Keep the places of what the data holds: an instance's own keys and what a patch
        replaced are gone, and a place left over must not answer for a new path."""
        keys: dict[Path_, Location] = {}
        values: dict[Path_, Location] = {}
        todo: list[tuple[Path_, Any]] = [((), data)]
        while todo:
            path, value = todo.pop()
            if path in self.values:
                values[path] = self.values[path]
            if path in self.keys:
                keys[path] = self.keys[path]
            if isinstance(value, dict):
                todo += [(path + (k,), v) for k, v in value.items()]
            elif isinstance(value, list):
                todo += [(path + (i,), v) for i, v in enumerate(value)]
        self.keys, self.values = keys, values

    def subsystems_of(self, agent_name: str, agent: Any, path: Path_,
                      namespace: dict[str, _Template], stack: tuple[str, ...]) -> Any:
        """An agent body with its subsystem instances expanded."""
        if not isinstance(agent, dict) or not isinstance(agent.get("subsystems"), dict):
            return agent
        subs: dict[str, Any] = {}
        for sname, sub in agent["subsystems"].items():
            spath = path + ("subsystems", sname)
            if _is_instance(sub):
                subs[sname] = self.instance(f"{agent_name}.{sname}", sub, self.out_src(spath),
                                            spath, namespace, "subsystem", stack)
            else:
                subs[sname] = sub
        return {**agent, "subsystems": subs}

    # one instance
    def instance(self, name: str, raw: dict[str, Any], src: _Src, out: Path_,
                 namespace: dict[str, _Template], kind: str, stack: tuple[str, ...]) -> Any:
        where = src.key()
        self.count += 1
        if self.count > MAX_INSTANCES:
            self.error(where, f"more than {MAX_INSTANCES} instances in the spec",
                       hint="an instance inside a template counts once for each of its uses")
            raise _TooBig
        for key in raw:
            if key not in _INSTANCE_KEYS:
                self.error(src.key((key,)), f"unknown key '{key}' in instance '{name}'",
                           hint=did_you_mean(key, _INSTANCE_KEYS)
                           or "an instance takes its body from the template; what differs is "
                              "given in 'with'")
                return None
        tname = raw["instance_of"]
        if not isinstance(tname, str) or tname not in namespace:
            shown = tname if isinstance(tname, str) else _shown(tname)
            self.error(src.value(("instance_of",)), f"unknown template '{str(shown)[:60]}'",
                       hint=(did_you_mean(shown, namespace) if isinstance(shown, str) else None)
                       or (f"the templates: {', '.join(namespace)}" if namespace
                           else "define it under 'templates'"))
            return None
        template = namespace[tname]
        if template.kind != kind:
            self.error(src.value(("instance_of",)),
                       f"'{tname}' is {'an' if template.kind == 'agent' else 'a'} "
                       f"{template.kind} template; '{name}' is {'an' if kind == 'agent' else 'a'}"
                       f" {kind}", hint=f"instantiate a {kind} template here")
            return None
        key = f"{template.where}:{tname}"
        if key in stack:
            self.error(src.value(("instance_of",)),
                       f"template '{tname}' instantiates itself ("
                       + " -> ".join([*(s.rsplit(":", 1)[1] for s in stack), tname]) + ")",
                       hint="a template's body may not be an instance of itself")
            return None
        if len(stack) >= MAX_INSTANCE_DEPTH:
            self.error(where, f"instances nested more than {MAX_INSTANCE_DEPTH} deep")
            return None
        args = self.arguments(name, raw, src, template)
        if args is None:
            return None
        via = f"in instance {name} ({plain(where)})"
        if isinstance(where, InstanceLocation) and where.via:
            via += f", {where.via}"
        ctx = _Ctx(name, template, via, args)
        self.current = where
        number = len(self.instances)
        self.instances.append(ir.Instance(
            name, kind, tname, plain(template.where), plain(where),
            tuple((p, _flow(v), given) for p, (v, _, given) in args.items())))
        body = self.substitute(template.body, template.body_src, (), out, ctx)
        if template.devices is not None and template.devices_src is not None:
            self.add_devices(template, ctx)
        inner = (*stack, key)
        if _is_instance(body):
            body = self.instance(name, body, self.out_src(out), out, template.namespace, kind,
                                 inner)
        elif kind == "agent":
            body = self.subsystems_of(name, body, out, template.namespace, inner)
        if isinstance(body, dict) and "meaning" in raw:
            body["meaning"] = raw["meaning"]
            self.keys[out + ("meaning",)] = src.key(("meaning",))
            self.values[out + ("meaning",)] = src.value(("meaning",))
        if isinstance(body, dict) and "patch" in raw:
            if not isinstance(raw["patch"], dict):
                self.error(src.value(("patch",)), "patch: expected a mapping of what to change",
                           hint="patch: {subsystems: {c: {memory: {k: {init: 2}}}}}")
                return None
            changes: list[tuple[str, str]] = []
            before = _device_peers(body, kind)
            body = self.merge(body, raw["patch"], src.at("patch"), (), out, name, changes)
            self.instances[number] = replace(self.instances[number], patched=tuple(changes))
            renamed = _renamed_devices(before, _device_peers(body, kind))
            nested = self.device_names.get(out, {})  # a body that is an instance itself
            renamed.update({d: None if m is None else renamed.get(m, m)
                            for d, m in nested.items()})
            if renamed:
                self.device_names[out] = renamed
        return body

    def merge(self, base: dict[str, Any], patch: dict[str, Any], src: _Src, rel: Path_,
              out: Path_, name: str, changes: list[tuple[str, str]]) -> dict[str, Any]:
        """The body with an instance's patch: a mapping merges key by key, any other value
        replaces what the body has there, and null removes the key (each change listed)."""
        result = dict(base)
        for k, v in patch.items():
            path, here = out + (k,), rel + (k,)
            dotted = ".".join(str(p) for p in here)
            if v is None:
                if k not in result:
                    self.error(src.key(here), f"the patch of instance '{name}' removes '{k}', "
                               "which the body does not have",
                               hint=did_you_mean(k, result) or f"the body has: "
                               f"{', '.join(map(str, result))}")
                    continue
                del result[k]
                changes.append((dotted, "removed"))
            elif isinstance(v, dict) and isinstance(result.get(k), dict):
                result[k] = self.merge(result[k], v, src, here, path, name, changes)
            elif isinstance(v, dict) and isinstance(result.get(k), list):
                result[k] = self.merge_list(result[k], v, src, here, path, name, changes)
            else:
                changes.append((dotted, "replaced" if k in result else "added"))
                self.keys[path] = src.key(here)
                result[k] = self.copy(copy.deepcopy(v), src, here, path, "")
        return result

    def merge_list(self, base: list[Any], patch: dict[str, Any], src: _Src, rel: Path_,
                   out: Path_, name: str, changes: list[tuple[str, str]]) -> list[Any]:
        """A list patched by a mapping: an item's index (as in the body) merges into, replaces
        or (null) removes that item; `append` adds a list of items at the end."""
        result: list[Any] = list(base)
        removed: list[int] = []
        for k, v in patch.items():
            here = rel + (k,)
            dotted = ".".join(str(p) for p in here)
            if k == "append":
                if not isinstance(v, list):
                    self.error(src.value(here), "append: expected a list of items to add",
                               hint="append: [ITEM, ...]")
                continue
            if not (k.isdigit() and int(k) < len(base)):
                self.error(src.key(here), f"the patch of instance '{name}' names item '{k}' of "
                           f"a list of {len(base)}",
                           hint=f"name an item by its index, 0 to {len(base) - 1}, or add "
                           "items with 'append'" if base else "add items with 'append'")
                continue
            i = int(k)
            if v is None:
                removed.append(i)
                changes.append((dotted, "removed"))
            elif isinstance(v, dict) and isinstance(base[i], dict):
                result[i] = self.merge(base[i], v, src, here, out + (i,), name, changes)
            else:
                changes.append((dotted, "replaced"))
                result[i] = self.copy(copy.deepcopy(v), src, here, out + (i,), "")
        kept = [item for i, item in enumerate(result) if i not in removed]
        # the kept items move up (in order): their places go with them
        for new, old in enumerate(i for i in range(len(result)) if i not in removed):
            if new != old:
                self.move(result[old], out + (old,), out + (new,))
        for n, item in enumerate(patch.get("append") or []):
            here = rel + ("append", n)
            # said as the item's index in the patched list, as a designer reads the body
            changes.append((".".join(str(p) for p in rel + (len(kept),)), "added"))
            kept.append(self.copy(copy.deepcopy(item), src, here, out + (len(kept),), ""))
        return kept

    def move(self, value: Any, old: Path_, new: Path_) -> None:
        """Give the places of `value` at `old` to `new` (an item that moved up in its list);
        the cost is the item's size."""
        for table in (self.keys, self.values):
            if old in table:
                table[new] = table.pop(old)
        if isinstance(value, dict):
            for k, v in value.items():
                self.move(v, old + (k,), new + (k,))
        elif isinstance(value, list):
            for i, v in enumerate(value):
                self.move(v, old + (i,), new + (i,))

    def arguments(self, name: str, raw: dict[str, Any], src: _Src, template: _Template
                  ) -> dict[str, tuple[Any, _Src, bool]] | None:
        given = raw.get("with", {})
        if not isinstance(given, dict):
            self.error(src.value(("with",)), "with: expected a mapping of parameter values",
                       hint="with: {PARAM: VALUE, ...}")
            return None
        ok = True
        args: dict[str, tuple[Any, _Src, bool]] = {}
        for pname, value in given.items():
            if pname not in template.params:
                self.error(src.key(("with", pname)),
                           f"template '{template.name}' has no parameter '{pname}'",
                           hint=did_you_mean(pname, template.params)
                           or (f"its parameters: {', '.join(template.params)}"
                               if template.params else "it has no parameters"))
                ok = False
                continue
            param = template.params[pname]
            problem = conforms(param.type or "any", value)
            if problem is not None:
                self.error(src.value(("with", pname)), f"{pname}: {problem}",
                           hint=f"parameter '{pname}' of template '{template.name}' is of type "
                                f"{param.type}")
                ok = False
                continue
            args[pname] = (value, src.at("with", pname), True)
        for param in template.params.values():
            if param.name in args or param.name in given:
                continue
            if not param.has_default:
                self.error(src.key(), f"instance '{name}' does not set parameter "
                                      f"'{param.name}' of template '{template.name}'",
                           hint=f"add '{param.name}: VALUE' under 'with' ({param.type}: "
                                f"{param.meaning}); it has no default")
                ok = False
                continue
            args[param.name] = (param.default, param.src, False)
        # in the template's order, as the description lists them
        return {p: args[p] for p in template.params if p in args} if ok else None

    def add_devices(self, template: _Template, ctx: _Ctx) -> None:
        """The devices of the template, named for this instance, join the spec's."""
        assert template.devices is not None and template.devices_src is not None
        src = template.devices_src
        for key, device in template.devices.items():
            kwhere = src.key((key,))
            name = self.key_text(key, kwhere, ctx)
            if name is None:
                continue
            if name in self.devices:
                first = self.keys.get(("devices", name))
                before = (f" (first {first.via})" if isinstance(first, InstanceLocation)
                          and first.via else f" (first at {first})" if first else "")
                self.error(self.at(kwhere, ctx), f"device '{name}' is declared twice{before}",
                           hint="give each instance its own device names (a parameter)")
                continue
            self.keys[("devices", name)] = self.at(kwhere, ctx)
            self.devices[name] = self.substitute(device, src, (key,), ("devices", name), ctx)

    # substitution
    def at(self, where: Location, ctx: _Ctx) -> Location:
        via = ctx.via
        if isinstance(where, InstanceLocation) and where.via:
            via = f"{via}, {where.via}"
        return InstanceLocation(where.file, where.line, where.col, via)

    def grow(self, value: Any = None, *, nodes: int = 1, chars: int = 0) -> None:
        """Count what the expansion makes: nodes, and the characters of its texts."""
        self.nodes += nodes
        self.chars += chars + (len(value) if isinstance(value, str) else 0)
        where = self.current or Location(self.doc.file, 1, 1)
        if self.nodes > MAX_EXPANDED_NODES:
            self.error(where, f"the instances expand to more than {MAX_EXPANDED_NODES} nodes",
                       hint="each instance copies its template's body; use fewer or smaller")
            raise _TooBig
        if self.chars > MAX_EXPANDED_CHARS:
            self.error(where, f"the instances' texts expand to more than {MAX_EXPANDED_CHARS} "
                       "characters", hint="a long value put in many places multiplies it")
            raise _TooBig

    def substitute(self, value: Any, src: _Src, rel: Path_, out: Path_, ctx: _Ctx) -> Any:
        where = src.value(rel)
        self.grow(value if isinstance(value, str) and "$" not in value else None)
        self.values[out] = self.at(where, ctx)
        if isinstance(value, dict):
            result: dict[str, Any] = {}
            for k, v in value.items():
                kwhere = src.key(rel + (k,))
                nk = self.key_text(k, kwhere, ctx)
                if nk is None:
                    continue
                if nk in result:
                    self.error(self.at(kwhere, ctx), f"key '{nk}' given twice once the "
                               "parameters are substituted",
                               hint="the instance's values make two keys equal")
                    continue
                self.keys[out + (nk,)] = self.at(kwhere, ctx)
                result[nk] = self.substitute(v, src, rel + (k,), out + (nk,), ctx)
            return result
        if isinstance(value, list):
            return [self.substitute(v, src, rel + (i,), out + (i,), ctx)
                    for i, v in enumerate(value)]
        if isinstance(value, str):
            whole = _WHOLE.match(value)
            if whole is not None:
                return self.whole(whole.group(1), where, out, ctx)
            if "$" in value:
                return self.text(value, where, ctx, out)
        return value

    def whole(self, pname: str, where: Location, out: Path_, ctx: _Ctx) -> Any:
        value, vsrc, given = ctx.args[pname]
        note = f"parameter {pname} of instance {ctx.name}, put at {plain(where)}"
        if not given:
            note = f"the default of {note}"
        return self.copy(copy.deepcopy(value), vsrc, (), out, note)

    def copy(self, value: Any, src: _Src, rel: Path_, out: Path_, note: str) -> Any:
        """Copy `value` to `out` with its places (and `note`, what brought it there)."""
        where = src.value(rel)
        self.grow(value)
        self.values[out] = _noted(where, note)
        if isinstance(value, dict):
            for k, v in value.items():
                self.keys[out + (k,)] = _noted(src.key(rel + (k,)), note)
                self.copy(v, src, rel + (k,), out + (k,), note)
        elif isinstance(value, list):
            for i, v in enumerate(value):
                self.copy(v, src, rel + (i,), out + (i,), note)
        return value

    def text(self, value: str, where: Location, ctx: _Ctx, out: Path_ | None = None
             ) -> str | None:
        """`value` with its parameters' text put in; for a value at `out`, what was replaced
        where is kept, so a column in the result can be found in the text as written."""
        parts: list[str] = []
        spans: list[tuple[int, int, int, int]] = []  # (start, end) in the result, as written
        at = size = 0
        for m in _PLACE.finditer(value):
            if m.group(0) == "$${":
                put = "${"
            else:
                arg = ctx.args[m.group(1)][0]
                if isinstance(arg, bool):
                    put = "true" if arg else "false"
                elif isinstance(arg, (str, int, float)):
                    put = str(arg)
                else:
                    pname = m.group(1)
                    self.error(self.at(where, ctx), f"${{{pname}}} is {_kind_words(arg)}: it "
                               "can be a whole value, not part of a text",
                               hint=f"write the value as just ${{{pname}}}")
                    return None
            parts.append(value[at:m.start()])
            size += m.start() - at
            self.grow(nodes=0, chars=len(put))  # before the text is made: it may be huge
            spans.append((size, size + len(put), m.start(), m.end()))
            parts.append(put)
            size += len(put)
            at = m.end()
        parts.append(value[at:])
        result = "".join(parts)
        self.grow(nodes=0, chars=len(value))  # the text's own characters (about)
        if out is not None and spans:
            self.written[out] = (result, value, tuple(spans))
        return result

    def key_text(self, key: str, where: Location, ctx: _Ctx) -> str | None:
        if "$" not in key:
            return key
        whole = _WHOLE.match(key)
        if whole is not None:
            arg = ctx.args[whole.group(1)][0]
            if not isinstance(arg, str):
                self.error(self.at(where, ctx), f"key ${{{whole.group(1)}}} is "
                           f"{_kind_words(arg)}; a key must be a name",
                           hint="give the parameter a name as its value")
                return None
        return self.text(key, where, ctx)


def _device_peers(body: Any, kind: str) -> dict[tuple[str, str, str], str]:
    """(subsystem, inputs|outputs, buffer) -> the peer it names, where that is a plain name
    (a device; a subsystem's buffer is SUB.BUFFER) in an agent's or a subsystem's body."""
    if not isinstance(body, dict):
        return {}
    subs = body.get("subsystems") if kind == "agent" else {"": body}
    out: dict[tuple[str, str, str], str] = {}
    for sname, sub in subs.items() if isinstance(subs, dict) else ():
        for section, peer in (("inputs", "from"), ("outputs", "to")):
            buffers = sub.get(section) if isinstance(sub, dict) else None
            for bname, buffer in buffers.items() if isinstance(buffers, dict) else ():
                name = buffer.get(peer) if isinstance(buffer, dict) else None
                if isinstance(name, str) and name and "." not in name:
                    out[(str(sname), section, str(bname))] = name
    return out


def _renamed_devices(before: Mapping[tuple[str, str, str], str],
                     after: Mapping[tuple[str, str, str], str]) -> dict[str, str | None]:
    """The template's devices an instance's patch binds elsewhere: each to the one device its
    buffers name after the patch, or None if they name several."""
    found: dict[str, set[str]] = {}
    for buffer, device in before.items():
        if buffer in after:
            found.setdefault(device, set()).add(after[buffer])
    return {device: (next(iter(now)) if len(now) == 1 else None)
            for device, now in found.items() if now != {device}}


def _noted(where: Location, note: str) -> Location:
    return InstanceLocation(where.file, where.line, where.col, note) if note else where


def _kind_words(value: Any) -> str:
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    if value is None:
        return "null"
    return _shown(value)


def _flow(value: Any) -> str:
    """A value as one line of YAML flow text (for the description)."""
    text = json.dumps(value, separators=(", ", ": "))
    if isinstance(value, str) and _PLAIN.match(value):
        return value
    return text if len(text) <= 120 else text[:117] + "..."


def _is_instance(value: Any) -> bool:
    return isinstance(value, dict) and "instance_of" in value


def _has_instances(data: dict[str, Any]) -> bool:
    agents = data.get("agents")
    if not isinstance(agents, dict):
        return False
    for agent in agents.values():
        if _is_instance(agent):
            return True
        subs = agent.get("subsystems") if isinstance(agent, dict) else None
        if isinstance(subs, dict) and any(_is_instance(s) for s in subs.values()):
            return True
    return False


def expand(doc: LocatedDoc) -> LocatedDoc:
    """The document with its instances expanded (the same document when it has none).

    Raises SpecError with every problem found in the templates and the instances; the
    diagnostics may carry InstanceLocations (see `unfold`).
    """
    data = doc.data
    if not isinstance(data, dict) or ("templates" not in data and not _has_instances(data)):
        return doc
    root = Path(doc.file).resolve().parent if not doc.file.startswith("<") else None
    reader = _Reader(root)
    namespace = reader.namespace(doc, (Path(doc.file).resolve(),) if root else ())
    if any(d.severity == "error" for d in reader.errors):
        raise SpecError(reader.errors)
    expander = _Expander(doc, reader)
    try:
        out = expander.run(namespace)
    except _TooBig:
        raise SpecError(reader.errors) from None
    if any(d.severity == "error" for d in reader.errors):
        raise SpecError(reader.errors)
    return ExpandedDoc(out, doc.file, expander.keys, expander.values, doc.text,
                       texts={**doc.texts, **reader.texts},
                       instances=tuple(expander.instances), written=expander.written,
                       device_names=expander.device_names,
                       warnings=tuple(d for d in reader.errors if d.severity == "warning"))


def expanded(doc: LocatedDoc) -> LocatedDoc:
    """`expand`, its diagnostics unfolded: for callers that change the expanded data before
    checking it (campaign overrides name the paths of the expanded spec)."""
    try:
        return expand(doc)
    except SpecError as exc:
        raise SpecError(unfold(exc.diagnostics)) from None
