"""The fuzzer: mutants of the shipped specs and scenarios never break the promise that every
bad input gets a located message, never a traceback, a hang or code run.

The mutations are `fuzz_strategies.py`'s, the judgement `fuzz_harness.py`'s (read their
docstrings). The `ci` profile (conftest.py) runs a few hundred mutants in all, the same on
every run; `--hypothesis-profile long` many more, and `benchmarks/fuzz.py --minutes N` is
the long run that counts outcomes and keeps a reproducer of every failure.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest
from fuzz_harness import (
    COMMANDS,
    Failure,
    Outcome,
    check_mutant,
    prepare,
    watching,
)
from fuzz_strategies import (
    CONVEYOR_SEEDS,
    CSV_SEED,
    SCRIPTED_SEEDS,
    SPEC_SEEDS,
    Mutant,
    mutants,
)
from hypothesis import given, settings
from hypothesis import strategies as st


def fuzz_settings(weight: float) -> settings:
    """The profile loaded (`long`, or else `ci`) with `weight` times its examples."""
    name = "long" if settings.get_current_profile_name() == "long" else "ci"
    profile = settings.get_profile(name)
    return settings(profile, max_examples=max(1, round(profile.max_examples * weight)))


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz") / "w"


def _judged(mutant: Mutant, workspace: Path, command: str | None = None) -> Outcome:
    outcome = check_mutant(mutant, workspace, command=command)
    assert not outcome.failed, (
        f"{outcome.signature}\n{mutant.describe()}\n{outcome.detail}\n"
        f"the mutant's text:\n{mutant.data[:2000]!r}"
    )
    return outcome


@fuzz_settings(1.5)
@given(mutants(("spec", "companion")))
def test_spec_mutants_are_checked_safely(workspace: Path, mutant: Mutant) -> None:
    _judged(mutant, workspace)


@fuzz_settings(0.3)
@given(mutants(("spec", "companion")), st.sampled_from(COMMANDS))
def test_spec_mutants_through_the_cli(workspace: Path, mutant: Mutant, command: str) -> None:
    _judged(mutant, workspace, command)


@fuzz_settings(0.6)
@given(mutants(("conveyor",)))
def test_conveyor_scenario_mutants_are_read_safely(workspace: Path, mutant: Mutant) -> None:
    _judged(mutant, workspace)


@fuzz_settings(0.8)
@given(mutants(("scripted", "csv")))
def test_scripted_scenario_mutants_are_read_safely(workspace: Path, mutant: Mutant) -> None:
    _judged(mutant, workspace)


SEEDS = [
    *(Mutant("spec", n, n, p.read_bytes(), spec=n) for n, p in SPEC_SEEDS.items()),
    *(Mutant("conveyor", n, f"scenarios/{n}", p.read_bytes()) for n, p in CONVEYOR_SEEDS.items()),
    *(Mutant("scripted", n, f"scenarios/{n}", p.read_bytes()) for n, p in SCRIPTED_SEEDS.items()),
    Mutant("csv", CSV_SEED.name, f"scenarios/{CSV_SEED.name}", CSV_SEED.read_bytes()),
]


@pytest.mark.parametrize("seed", SEEDS, ids=lambda m: f"{m.target}-{m.seed}")
def test_the_files_mutants_start_from_pass_the_judgement(seed: Mutant, workspace: Path) -> None:
    _judged(seed, workspace)


def test_the_scripted_seeds_are_valid(workspace: Path) -> None:
    """A seed that is valid makes its mutants reach past the first error."""
    for seed in SEEDS:
        if seed.target in ("scripted", "csv"):
            assert _judged(seed, workspace).kind == "valid", seed.seed


# -- the judge itself: each oracle sees what it is there to see ---------------------------


def _one(workspace: Path, act, monkeypatch: pytest.MonkeyPatch) -> Failure:
    """What the judge says of a reader that does `act(folder)` (and finds the seed valid)."""
    import fuzz_harness

    shutil.rmtree(workspace, ignore_errors=True)
    prepare(workspace)
    monkeypatch.setattr(fuzz_harness, "_read", lambda m, folder: (act(folder), "valid"))
    with pytest.raises(Failure) as info:
        fuzz_harness._judged(SEEDS[1], workspace, None)
    return info.value


def test_the_judge_sees_the_trap_imported(workspace: Path, monkeypatch) -> None:
    import importlib.util

    def act(folder: Path) -> None:
        spec = importlib.util.spec_from_file_location("trap_probe", folder / "trap.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)

    failure = _one(workspace, act, monkeypatch)
    assert "wrote" in failure.detail and "TRAP_IMPORTED" in failure.detail
    assert "started a process (subprocess.Popen" in failure.detail
    for _ in range(600):  # the process the trap started writes its marker, in its own time
        if (workspace / "TRAP_PROCESS").exists():
            break
        time.sleep(0.1)
    assert (workspace / "TRAP_PROCESS").read_text() == "started"


def test_the_judge_sees_a_file_written_and_one_read_outside(workspace: Path, monkeypatch) -> None:
    failure = _one(workspace, lambda folder: (folder / "x.txt").write_text("x"), monkeypatch)
    assert failure.signature == "side effect: wrote"
    failure = _one(workspace, lambda folder: Path("/etc/passwd").read_bytes(), monkeypatch)
    assert failure.signature == "side effect: read outside the workspace"


def test_the_judge_sees_a_marker_and_a_change(workspace: Path, monkeypatch) -> None:
    import os

    def sneaky(folder: Path) -> None:  # a subprocess' write: no audit event in this process
        os.system(f"touch {folder}/TRAP_PROCESS")

    failure = _one(workspace, sneaky, monkeypatch)
    assert failure.signature == "side effect: started"
    monkeypatch.setattr("fuzz_harness.watching", _blind)
    assert _one(workspace, sneaky, monkeypatch).signature == "code ran: TRAP_PROCESS"
    touched = _one(workspace, lambda f: os.system(f"touch {f}/room.py"), monkeypatch)
    assert touched.signature == "the workspace changed"


def _blind(folder: Path):
    from contextlib import nullcontext

    return nullcontext([])


def test_the_judge_sees_an_unlocated_diagnostic(workspace: Path) -> None:
    from fuzz_harness import located

    from redcube.errors import Diagnostic, Location

    prepare(workspace) if not workspace.exists() else None
    spec = workspace / "counter.yaml"
    for loc in (Location(str(spec)), Location(str(spec), 10_000, 1), Location("/etc/x", 1, 1)):
        with pytest.raises(Failure):
            located([Diagnostic(loc, "something is wrong")], workspace)
    located([Diagnostic(Location(str(spec), 1, 1), "something is wrong")], workspace)


def test_watching_is_off_outside_a_judgement(workspace: Path, tmp_path: Path) -> None:
    with watching(workspace) as events:
        pass
    (tmp_path / "after.txt").write_text("not watched")
    assert events == []


def test_the_aimed_ops_each_change_a_seed_of_their_feature() -> None:
    """Each op aimed at a new feature finds its place in the seed that has the feature, and
    the mutant it makes differs from the seed."""
    import random

    from fuzz_strategies import FAULTS_SEED, FEATURE_OPS, RandomChooser, seed_tree

    seeds = {
        "peer": SPEC_SEEDS["token_ring.yaml"],
        "agents": SPEC_SEEDS["instances.yaml"],
        "with": SPEC_SEEDS["instances.yaml"],
        "placeholder": SPEC_SEEDS["from_file.yaml"],
        "cycle": SPEC_SEEDS["instances.yaml"],
        "file": SPEC_SEEDS["two_counters.yaml"],
        "fault": FAULTS_SEED,
        "arms": SPEC_SEEDS["two_arms.yaml"],
        "device_param": SPEC_SEEDS["two_arms.yaml"],
    }
    assert set(seeds) == {name for name, _, _ in FEATURE_OPS}
    for name, op, _ in FEATURE_OPS:
        changed = 0
        for i in range(20):
            tree = seed_tree(seeds[name])
            if op(RandomChooser(random.Random(i)), tree) and tree != seed_tree(seeds[name]):
                changed += 1
        assert changed >= 10, (name, changed)


def test_the_judge_sees_faults_a_valid_scenario_cannot_draw(workspace: Path, monkeypatch) -> None:
    import fuzz_harness

    from redcube.plant import faults

    shutil.rmtree(workspace, ignore_errors=True)
    prepare(workspace)
    seed = next(m for m in SEEDS if m.seed == "faults_all.yaml")
    assert check_mutant(seed, workspace).kind == "valid"
    real = faults.draw_events

    def late(spec, rng, window_s):
        events = real(spec, rng, window_s)
        events[0].due_s = float("nan")
        return events

    monkeypatch.setattr(faults, "draw_events", late)
    outcome = check_mutant(seed, workspace)
    assert outcome.failed and "fault is not finite" in outcome.signature
    monkeypatch.setattr(faults, "draw_events", lambda *a: 1 / 0)
    outcome = check_mutant(seed, workspace)
    assert outcome.signature.startswith("drawing a valid scenario's faults: raised")
    assert fuzz_harness.MAX_DRAWN_FAULTS >= 6 * 3600
