"""YAML with positions: plain data plus a map from each key path to its line and column.

Every user file (spec, scenario) goes through here. The loader only composes YAML nodes
with PyYAML's safe machinery and builds plain data itself, so no tag can construct a Python
object; duplicate keys are errors; alias expansion is bounded so an alias bomb is refused
quickly and in bounded memory.
"""

from __future__ import annotations

import codecs
import json
import re
import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from redcube.errors import LINE_BREAK, Diagnostic, Location, SpecError
from redcube.errors import did_you_mean as did_you_mean  # the spec modules' import of it

MAX_FILE_BYTES = 2 * 1024 * 1024
"""Files larger than this are refused before parsing (a spec is a few hundred lines)."""
MAX_NODES = 50_000
"""Nodes in the document, aliases expanded; more is refused (an alias bomb, or a file that would
take PyYAML's pure-Python parser many seconds). The reference spec has about 900."""
MAX_CHARS = 10_000_000
"""Characters of the document's scalars, aliases expanded; more is refused (an alias of a
long text repeated: 90 KB of YAML took 0.7 GB and 4 s to refuse)."""
MAX_DEPTH = 100
"""Collections nested deeper than this are refused: PyYAML's scanner is quadratic in flow
nesting and its composer recursive, so `[[[[…` would otherwise hang or exhaust the stack."""

Path_ = tuple[str | int, ...]

_STANDARD_SCALARS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_INT = "tag:yaml.org,2002:int"
_STR = "tag:yaml.org,2002:str"
_FLOAT_12 = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)[eE][-+]?[0-9]{1,3}$")
_FLOAT = "tag:yaml.org,2002:float"
MAX_NUMBER_CHARS = 40
"""Longer numbers are refused before conversion (Python's own limit is 4300 digits)."""
INT_LIMIT = 2**63
"""Integers of this size or more are refused: every integer of a spec fits in 64 bits."""


def number_problem(text: str, is_int: bool) -> tuple[str, str | None] | None:
    """Why a plain scalar that YAML 1.1 reads as a number is refused, or None.

    Numbers must be what they look like: YAML 1.1's octal (`010` is 8), sexagesimal
    (`1:30` is 90) and underscored (`1_0` is 10) forms are refused with a hint, and so are
    numbers too long or too large to be meant.
    """
    body = text.lstrip("+-")
    if len(text) > MAX_NUMBER_CHARS:
        return (
            f"number of {len(text)} characters: too long to be meant",
            "a spec's numbers are short",
        )
    if ":" in body:
        return f"'{text}' is read as a base-60 number by YAML 1.1", "quote it if it is text"
    if "_" in body:
        return f"'{text}' has an underscore", f"write {text.replace('_', '')}"
    if is_int:
        if len(body) > 1 and body[0] == "0" and body[1].isdigit():
            return (
                f"'{text}' has a leading zero (YAML 1.1 reads it as octal)",
                f"write {text[: len(text) - len(body)]}{body.lstrip('0') or '0'}",
            )
        if body.lower().startswith("0b"):
            return f"'{text}' is a binary number", "write it in decimal"
        try:
            value = int(text, 0)
        except ValueError:
            return None
        if abs(value) >= INT_LIMIT:
            return f"integer {text} is out of range (below 2^63 in size)", None
        return None
    low = body.lower()
    if low in (".inf", ".nan"):
        return None
    try:
        number = float(text.replace("_", ""))
    except ValueError:
        return None
    if number in (float("inf"), float("-inf")):
        return f"number {text} is out of range (at most about 1.8e308)", None
    return None


_BOOL = "tag:yaml.org,2002:bool"


@dataclass
class LocatedDoc:
    """Plain YAML data and where each piece of it stands in the file."""

    data: Any
    file: str
    key_locations: dict[Path_, Location] = field(default_factory=dict)
    value_locations: dict[Path_, Location] = field(default_factory=dict)
    text: str = ""
    texts: dict[str, str] = field(default_factory=dict)
    """The text of the other files some of the data comes from (templates), by file name."""
    device_refs: dict[Path_, tuple[str, str]] = field(default_factory=dict)
    """Where a device parameter was put in (`{device_param: ...}`, redcube.spec.devparams):
    the device and the parameter's key path, so the description can name it."""

    def text_of(self, file: str) -> str:
        """The text of `file`: this document's, or that of a file its templates come from."""
        return self.text if file == self.file else self.texts.get(file, "")

    def as_written(self, path: Sequence[str | int], col: int, text: str) -> tuple[int, str]:
        """Column `col` of the text at `path` as the file writes it: the same, unless a
        template put values into it (`redcube.spec.templates.ExpandedDoc`)."""
        return col, text

    def locate(self, path: Sequence[str | int], *, key: bool = False) -> Location:
        """The location of `path`, falling back to the nearest parent that exists."""
        path = tuple(path)
        while True:
            table = self.key_locations if key else self.value_locations
            if path in table:
                return table[path]
            if path in self.value_locations:
                return self.value_locations[path]
            if not path:
                return Location(self.file, 1, 1)
            path = path[:-1]

    def diag(
        self,
        path: Sequence[str | int],
        message: str,
        *,
        key: bool = False,
        hint: str | None = None,
        severity: str = "error",
    ) -> Diagnostic:
        return Diagnostic(self.locate(path, key=key), message, severity, hint)


def _loc(file: str, mark: Any) -> Location:
    if mark is None:
        return Location(file, 1, 1)
    return Location(file, mark.line + 1, mark.column + 1)


class _Builder:
    def __init__(self, file: str) -> None:
        self.file = file
        self.doc = LocatedDoc(None, file)
        self.errors: list[Diagnostic] = []
        self.constructor = yaml.constructor.SafeConstructor()

    def build(self, node: yaml.Node, path: Path_) -> Any:
        """Plain data from a node that `_refuse_expansion` has sized (at most MAX_NODES,
        keys counted): building it visits no more nodes than that."""
        self.doc.value_locations.setdefault(path, _loc(self.file, node.start_mark))
        if isinstance(node, yaml.MappingNode):
            if node.tag != _MAP:
                self._bad_tag(node)
                return None
            return self._mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ:
                self._bad_tag(node)
                return None
            return [self.build(item, path + (i,)) for i, item in enumerate(node.value)]
        if node.tag == _TIMESTAMP:
            return str(node.value)
        if node.tag == _BOOL and node.value.lower() not in ("true", "false"):
            # YAML 1.1 reads yes/no/on/off/y/n as booleans; a spec follows YAML 1.2 here,
            # so an enum value like `on` or `OFF` stays the string it looks like.
            return str(node.value)
        if node.tag not in _STANDARD_SCALARS:
            self._bad_tag(node)
            return None
        exponent = (
            node.tag == _STR
            and isinstance(node, yaml.ScalarNode)
            and node.style is None
            and _FLOAT_12.match(node.value)
        )
        if exponent or node.tag in (_INT, _FLOAT):
            # Plain numbers, `1e5` (a float in YAML 1.2, a string to PyYAML's 1.1) and numbers
            # tagged explicitly (`!!int "…"`) alike: each must be what it looks like.
            problem = number_problem(node.value, node.tag == _INT)
            if problem is not None:
                message, hint = problem
                self.errors.append(Diagnostic(_loc(self.file, node.start_mark), message, hint=hint))
                return None
            if exponent:
                return float(node.value)
        try:
            return self.constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError, TypeError) as exc:
            self.errors.append(
                Diagnostic(_loc(self.file, node.start_mark), f"invalid scalar: {exc}")
            )
            return None

    def _mapping(self, node: yaml.MappingNode, path: Path_) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                self.errors.append(
                    Diagnostic(
                        _loc(self.file, key_node.start_mark),
                        "merge keys ('<<') are not supported",
                        hint="write the keys out, or use an alias for a whole value",
                    )
                )
                continue
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag not in _STANDARD_SCALARS:
                self.errors.append(
                    Diagnostic(_loc(self.file, key_node.start_mark), "a key must be a plain scalar")
                )
                continue
            # A key is a name: its text as written, so `on:` or `no:` is not read as a bool.
            key = str(key_node.value)
            kpath = path + (key,)
            kloc = _loc(self.file, key_node.start_mark)
            if key in out:
                first = self.doc.key_locations.get(kpath)
                self.errors.append(
                    Diagnostic(
                        kloc,
                        f"duplicate key '{key}'"
                        + (f" (first defined at line {first.line})" if first else ""),
                        hint="each key may appear once in a mapping; remove or rename one",
                    )
                )
                continue
            self.doc.key_locations[kpath] = kloc
            out[key] = self.build(value_node, kpath)
        return out

    def _bad_tag(self, node: yaml.Node) -> None:
        tag = node.tag
        hint = "a spec is plain data: mappings, lists, strings, numbers, booleans"
        if tag.startswith("tag:yaml.org,2002:python/"):
            message = f"Python object tag '!!{tag[len('tag:yaml.org,2002:') :]}' is refused"
        else:
            message = f"unsupported YAML tag '{tag}'"
        self.errors.append(Diagnostic(_loc(self.file, node.start_mark), message, hint=hint))


class _TooBig(Exception):
    pass


class _TooDeep(Exception):
    def __init__(self, mark: Any) -> None:
        super().__init__("too deep")
        self.mark = mark


class _LimitedLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing deep nesting and too many nodes while it reads."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._nodes = 0
        self._depth = 0

    def fetch_flow_collection_start(self, TokenClass: Any) -> None:  # noqa: N803 (PyYAML's name)
        if self.flow_level >= MAX_DEPTH:
            raise _TooDeep(self.get_mark())
        super().fetch_flow_collection_start(TokenClass)

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._nodes += 1
        if self._nodes > MAX_NODES:
            raise _TooBig
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                # types-PyYAML leaves Parser.peek_event unannotated
                event = self.peek_event()  # type: ignore[no-untyped-call]
                raise _TooDeep(event.start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _refuse_expansion(root: yaml.Node, file: str) -> None:
    """Refuse an alias that contains itself, or a document whose aliases expand it beyond
    MAX_NODES, before building anything: shared nodes are sized once, so this is quick."""
    sizes: dict[int, int] = {}
    lengths: dict[int, int] = {}  # the characters of the node's scalars, aliases expanded
    active: set[int] = set()

    def size(node: yaml.Node) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in active:
            raise SpecError(
                [
                    Diagnostic(
                        _loc(file, node.start_mark),
                        "recursive alias: this node contains an alias to itself",
                        hint="an alias may repeat a value, not nest it inside itself",
                    )
                ]
            )
        active.add(key)
        total = 1
        children: list[yaml.Node] = []
        if isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        elif isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        total += sum(size(child) for child in children)
        lengths[key] = sum(lengths[id(child)] for child in children) + (
            len(node.value) if isinstance(node, yaml.ScalarNode) else 0
        )
        active.discard(key)
        sizes[key] = total
        return total

    try:
        total = size(root)
    except RecursionError:
        raise SpecError([Diagnostic(Location(file, 1, 1), "YAML nesting too deep")]) from None
    if total > MAX_NODES:
        raise SpecError(
            [
                Diagnostic(
                    Location(file, 1, 1),
                    f"document expands to {total} nodes, more than the limit of {MAX_NODES} "
                    "(alias bomb?)",
                    hint="aliases may be used, but not to multiply the document",
                )
            ]
        )
    if lengths[id(root)] > MAX_CHARS:
        raise SpecError(
            [
                Diagnostic(
                    Location(file, 1, 1),
                    f"document expands to {lengths[id(root)]} characters of text, more than "
                    f"the limit of {MAX_CHARS} (an alias of a long text repeated?)",
                    hint="aliases may be used, but not to multiply the document",
                )
            ]
        )


def parse_yaml(text: str, file: str = "<string>") -> LocatedDoc:
    """Parse one YAML document from text; raise SpecError with every problem found."""
    if "\x00" in text:
        raise SpecError([Diagnostic(Location(file, 1, 1), "file contains NUL bytes: not YAML")])
    try:
        nodes = list(yaml.compose_all(text, Loader=_LimitedLoader))
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        hint = None
        if "\\t" in problem or "'\\t'" in str(exc) or "tab" in problem:
            hint = "YAML indentation must use spaces, not tabs"
        elif (
            exc.context
            and exc.context_mark is not None
            and exc.problem_mark is not None
            and (exc.context_mark.line, exc.context_mark.column)
            != (exc.problem_mark.line, exc.problem_mark.column)
        ):
            start = exc.context_mark
            hint = (
                f"{exc.context}, which starts at line {start.line + 1}, column {start.column + 1}"
            )
        raise SpecError(
            [Diagnostic(_loc(file, mark), f"YAML syntax: {problem}", hint=hint)]
        ) from None
    except yaml.YAMLError as exc:
        raise SpecError([Diagnostic(Location(file, 1, 1), f"YAML syntax: {exc}")]) from None
    except RecursionError:
        raise SpecError([Diagnostic(Location(file, 1, 1), "YAML nesting too deep")]) from None
    except _TooDeep as exc:
        raise SpecError(
            [
                Diagnostic(
                    _loc(file, exc.mark),
                    f"YAML nested more than {MAX_DEPTH} levels deep",
                    hint="a spec is a few levels deep; look for unbalanced brackets",
                )
            ]
        ) from None
    except _TooBig:
        raise SpecError(
            [
                Diagnostic(
                    Location(file, 1, 1),
                    f"document has more than {MAX_NODES} nodes",
                    hint="a spec is a few thousand nodes at most",
                )
            ]
        ) from None
    if len(nodes) > 1:
        raise SpecError(
            [Diagnostic(_loc(file, nodes[1].start_mark), "more than one YAML document in the file")]
        )
    if nodes and nodes[0] is not None:
        _refuse_expansion(nodes[0], file)
    builder = _Builder(file)
    builder.doc.text = text
    if nodes and nodes[0] is not None:
        try:
            builder.doc.data = builder.build(nodes[0], ())
        except RecursionError:
            raise SpecError([Diagnostic(Location(file, 1, 1), "YAML nesting too deep")]) from None
    if builder.errors:
        raise SpecError(builder.errors)
    return builder.doc


def load_yaml(path: str | Path, *, what: str = "spec") -> LocatedDoc:
    """Read and parse a user file; a missing, unreadable, huge or non-UTF-8 file is a SpecError."""
    name = str(path)[:300]
    try:
        path = Path(path)
        exists, is_file = path.exists(), path.is_file()
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise SpecError(
            [Diagnostic(Location(name), f"{what} path is not usable: {reason}")]
        ) from None
    if not exists:
        raise SpecError([Diagnostic(Location(name), f"{what} file not found")])
    if not is_file:
        raise SpecError([Diagnostic(Location(name), f"{what} path is not a file")])
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise SpecError(
                [
                    Diagnostic(
                        Location(name),
                        f"file is {size} bytes; {what} files are limited to {MAX_FILE_BYTES} bytes",
                    )
                ]
            )
        raw = path.read_bytes()
    except OSError as exc:
        raise SpecError(
            [Diagnostic(Location(name), f"cannot read {what} file: {exc.strerror}")]
        ) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        # The decoder counts from after a byte-order mark; the text before the bad byte is
        # valid UTF-8 then, and its lines and characters give the place.
        bom = len(codecs.BOM_UTF8) if raw.startswith(codecs.BOM_UTF8) else 0
        lines = LINE_BREAK.split(raw[bom : bom + exc.start].decode("utf-8", errors="replace"))
        line, col = len(lines), len(lines[-1]) + 1
        raise SpecError(
            [Diagnostic(Location(name, line, col), "file is not UTF-8 text (binary?)")]
        ) from None
    doc = parse_yaml(text, name)
    if doc.data is None:
        raise SpecError(
            [
                Diagnostic(
                    Location(name, 1, 1), f"{what} file is empty", hint="see docs/spec-reference.md"
                )
            ]
        )
    return doc


M = TypeVar("M", bound=BaseModel)


def validate_model(model: type[M], doc: LocatedDoc, data: Any = None, base: Path_ = ()) -> M:
    """Validate `data` (default: the whole doc) against a pydantic model; located SpecError.

    Strictly, as JSON: a number must be written as a number and a boolean as one (no `"10"`
    or `true` where a number is wanted), while a list still fills a tuple.
    """
    payload = doc.data if data is None else data
    try:
        text = json.dumps(payload, allow_nan=True)
    except (TypeError, ValueError) as exc:  # plain YAML data always dumps; be safe anyway
        raise SpecError(
            [Diagnostic(Location(doc.file, 1, 1), f"cannot read the data: {exc}")]
        ) from None
    try:
        return model.model_validate_json(text, strict=True)
    except ValidationError as exc:
        found = pydantic_diagnostics(exc, doc, model, base)
        found.sort(key=lambda d: (d.location.line, d.location.col))  # in reading order
        raise SpecError(found) from None


def pydantic_diagnostics(
    exc: ValidationError, doc: LocatedDoc, model: type[BaseModel], base: Path_ = ()
) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    seen: set[tuple[Location, str]] = set()
    for err in exc.errors():
        path, fields = _data_path(doc, base, err["loc"], model)
        kind = err["type"]
        hint = None
        if kind == "extra_forbidden":
            key = str(path[-1]) if path else "?"
            message = f"unknown key '{key}'"
            hint = did_you_mean(key, fields) or (
                f"allowed keys: {', '.join(sorted(fields))}" if fields else None
            )
            location = doc.locate(path, key=True)
        elif kind == "missing":
            key = str(err["loc"][-1])
            owner = path[:-1] if path and path[-1] == key else path
            named = [p for p in owner if isinstance(p, str)]
            message = f"missing required key '{key}'" + (f" in '{named[-1]}'" if named else "")
            # Point at the key of the mapping that lacks it: `c:` rather than its first child.
            location = doc.locate(owner, key=True)
        else:
            message = (
                _name_message(kind, err.get("ctx") or {}, err.get("input"))
                or type_message(kind, err.get("input"))
                or _bound_message(kind, err.get("ctx") or {}, err.get("input"))
                or err["msg"]
            )
            if message.startswith("Value error, "):
                message = message[len("Value error, ") :]
            where = ".".join(str(p) for p in path if not isinstance(p, int))
            if where and kind not in ("value_error", "assertion_error"):
                message = f"{where.split('.')[-1]}: {message}"
            location = doc.locate(path)
        if (location, message) in seen:
            continue
        seen.add((location, message))
        out.append(Diagnostic(location, message, hint=hint))
    return out


_EXPECTED = {
    "int_type": "a whole number",
    "float_type": "a number",
    "bool_type": "true or false",
    "string_type": "text",
}


def type_message(kind: str, value: Any) -> str | None:
    """A type mismatch in the user's words: what was expected, and what was written."""
    expected = _EXPECTED.get(kind)
    if expected is None:
        return None
    if isinstance(value, bool):
        got = f"the boolean {str(value).lower()}"
    elif isinstance(value, str):
        got = f"the text '{value}'" + (
            " (numbers are written without quotes)" if _looks_numeric(value) else ""
        )
    elif isinstance(value, float):
        got = f"{value!r}" + (", which has a fractional part" if kind == "int_type" else "")
    elif value is None:
        got = "nothing (null)"
    else:
        got = f"a {type(value).__name__}"
    return f"expected {expected}, got {got}"


def _name_message(kind: str, ctx: dict[str, Any], value: Any) -> str | None:
    if kind != "string_pattern_mismatch" or ctx.get("pattern") != r"^[A-Za-z_][A-Za-z0-9_]*$":
        return None
    shown = str(value)[:60]
    return f"'{shown}' is not a name: letters, digits and _, not starting with a digit"


_BOUNDS = {
    "less_than_equal": ("le", "at most"),
    "less_than": ("lt", "less than"),
    "greater_than_equal": ("ge", "at least"),
    "greater_than": ("gt", "more than"),
}


def _bound_message(kind: str, ctx: dict[str, Any], value: Any) -> str | None:
    if kind not in _BOUNDS:
        return None
    key, words = _BOUNDS[kind]
    shown = value if not isinstance(value, str) or len(value) < 40 else value[:40] + "…"
    return f"must be {words} {ctx.get(key)}, not {shown}"


def _looks_numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _data_path(
    doc: LocatedDoc, base: Path_, loc: tuple[Any, ...], model: type[BaseModel]
) -> tuple[Path_, list[str]]:
    """Map a pydantic error location onto a path in the data; also the allowed keys there."""
    path: list[str | int] = list(base)
    node: Any = doc.data
    for b in base:
        node = _child(node, b)
    current: Any = model
    fields: list[str] = _fields_of(current)
    owner_fields = fields  # the keys allowed in the mapping that holds the last step
    for item in loc:
        child = _child(node, item)
        if child is _MISSING and not isinstance(item, (int, str)):
            continue
        if child is _MISSING and isinstance(node, dict) and item not in node:
            # Union member names and similar pydantic-only steps are not in the data.
            if isinstance(item, str) and item not in fields and path and item != loc[-1]:
                continue
            path.append(item)
            owner_fields = fields
            break
        path.append(item)
        node = child
        owner_fields = fields
        current = _field_model(current, item)
        fields = _fields_of(current)
    return tuple(path), owner_fields


_MISSING = object()


def _child(node: Any, item: Any) -> Any:
    if isinstance(node, dict) and item in node:
        return node[item]
    if isinstance(node, list) and isinstance(item, int) and 0 <= item < len(node):
        return node[item]
    return _MISSING


def _fields_of(model: Any) -> list[str]:
    if isinstance(model, type) and issubclass(model, BaseModel):
        return [f.alias or name for name, f in model.model_fields.items()]
    return []


def _field_model(model: Any, item: Any) -> Any:
    """The model (or container shape) one step below `model`, for did-you-mean lists."""
    if not (isinstance(model, type) and issubclass(model, BaseModel)):
        if isinstance(model, tuple):  # ("dict" | "list", item annotation)
            return _shape(model[1])
        return None
    for name, f in model.model_fields.items():
        if item in (name, f.alias):
            return _shape(f.annotation)
    return None


def _shape(ann: Any) -> Any:
    """An annotation reduced to a model, ("dict", value) or ("list", item), or itself."""
    origin = typing.get_origin(ann)
    args = typing.get_args(ann)
    if origin is typing.Annotated:
        return _shape(args[0])
    if origin in (typing.Union, types.UnionType):
        members = [a for a in args if a is not type(None)]
        models = [m for m in members if isinstance(m, type) and issubclass(m, BaseModel)]
        if len(members) == 1:
            return _shape(members[0])
        if len(models) == 1:
            return models[0]
        return ann
    if origin is dict and len(args) == 2:
        return ("dict", args[1])
    if origin is list and args:
        return ("list", args[0])
    return ann
