"""Loading never fails with anything but a located SpecError, whatever the file holds."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from spec_corpus import GOOD

from redcube.errors import SpecError
from redcube.spec.load import CheckResult, check_spec, load_spec

SETTINGS = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("garbage")
    shutil.copy(GOOD / "blocks.py", path / "blocks.py")
    return path


def _check(folder: Path, data: bytes) -> CheckResult:
    path = folder / "spec.yaml"
    path.write_bytes(data)
    result = check_spec(path)  # must not raise
    assert isinstance(result, CheckResult)
    for d in result.diagnostics:
        assert d.location.file == str(path)
        assert d.severity in ("error", "warning") and d.message
        d.render()  # with the excerpt
    return result


@SETTINGS
@given(st.binary(max_size=400))
def test_random_bytes(folder: Path, data: bytes) -> None:
    assert not _check(folder, data).ok


YAMLISH = st.text(alphabet=st.sampled_from(list("ab1_ :-?[]{},&*!|>'\"#%@`\t\n.~")), max_size=200)


@SETTINGS
@given(YAMLISH)
def test_random_yaml_like_text(folder: Path, text: str) -> None:
    _check(folder, text.encode())


SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(allow_nan=True),
    st.text(max_size=12),
    st.sampled_from(["identity", "FREE", "c.cmd", "true"]),
)
KEYS = st.one_of(
    st.text(max_size=8),
    st.sampled_from(
        [
            "redcube",
            "name",
            "agents",
            "subsystems",
            "kind",
            "period_ms",
            "behaviours",
            "initial",
            "terminal",
            "memory",
            "inputs",
            "outputs",
            "from",
            "to",
            "fields",
            "type",
            "init",
        ]
    ),
)
TREES = st.recursive(
    SCALARS,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(KEYS, inner, max_size=4)),
    max_leaves=20,
)


@SETTINGS
@given(st.dictionaries(KEYS, TREES, max_size=6))
def test_random_nested_mappings(folder: Path, data: dict[str, Any]) -> None:
    _check(folder, yaml.safe_dump(data, allow_unicode=True).encode())


GOOD_DATA = yaml.safe_load((GOOD / "minimal.yaml").read_text())


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, prefix + (i,))
    return out


PATHS = _paths(GOOD_DATA)[1:]


def _mutate(data: Any, path: tuple, value: Any, delete: bool) -> Any:
    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(data, dict):
        copy = dict(data)
        if delete and not rest:
            copy.pop(head, None)
        else:
            copy[head] = _mutate(data[head], rest, value, delete)
        return copy
    copy = list(data)
    if delete and not rest:
        copy.pop(head)
    else:
        copy[head] = _mutate(data[head], rest, value, delete)
    return copy


@settings(
    max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.lists(st.tuples(st.sampled_from(PATHS), TREES, st.booleans()), min_size=1, max_size=3))
def test_a_valid_spec_with_random_damage(
    folder: Path, damage: list[tuple[tuple, Any, bool]]
) -> None:
    data = GOOD_DATA
    for path, value, delete in damage:
        try:
            data = _mutate(data, path, value, delete)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier change removed that place
    _check(folder, yaml.safe_dump(data, allow_unicode=True, sort_keys=False).encode())


def test_the_undamaged_spec_is_valid(folder: Path) -> None:
    assert _check(folder, yaml.safe_dump(GOOD_DATA, sort_keys=False).encode()).ok


def test_load_spec_raises_only_spec_error(folder: Path) -> None:
    path = folder / "spec.yaml"
    for data in (b"\x00\xff", b"[", b"a: 1", b"redcube: 1\nname: x\nagents: {a: {subsystems: {}}}"):
        path.write_bytes(data)
        with pytest.raises(SpecError) as info:
            load_spec(path)
        assert info.value.diagnostics and str(info.value).startswith(str(path))
