"""Same seed, same run; another seed, another run; nothing leaks between cells."""

from __future__ import annotations

import numpy as np

from redcube.plant import CellConfig, Scenario

BUSY = Scenario.model_validate(
    {
        "seed": 11,
        "duration_s": 4.0,
        "belt": {"speed_mps": {"profile": "random_walk", "min": 0.08, "max": 0.10}},
        "cubes": {"spacing_m": [0.15, 0.25]},
    }
)

SMALL_CAMERA = CellConfig.model_validate({"camera": {"width": 160, "height": 120}})


def _run(make_cell, seed: int | None, camera_every: int = 0) -> tuple[list[dict], list]:
    cell = make_cell(BUSY, SMALL_CAMERA, seed=seed)
    trace = []
    while not cell.finished:
        cell.step()
        if camera_every and cell.tick % camera_every == 0:
            cell.read_camera()
        if cell.tick % 1000 == 0 and cell.cubes and cell.cube_pose(0) is not None:
            trace.append(cell.cube_pose(0)[0].tolist())
    return cell.summary()["cubes"], trace


def test_same_seed_gives_the_same_cubes_outcomes_and_motion(make_cell) -> None:
    first, trace_a = _run(make_cell, None)
    second, trace_b = _run(make_cell, None, camera_every=40)  # reading the camera changes nothing
    assert len(first) >= 3
    assert first == second
    assert trace_a == trace_b
    assert {c["outcome"] for c in first} == {"missed"}


def test_a_different_seed_gives_different_cubes(make_cell) -> None:
    base, _ = _run(make_cell, None)
    other, _ = _run(make_cell, 12)
    strip = [(c["color"], c["size_m"], c["yaw_deg"]) for c in base]
    assert strip != [(c["color"], c["size_m"], c["yaw_deg"]) for c in other]


def test_seed_override_equals_the_same_seed_in_the_file(make_cell) -> None:
    a = make_cell(BUSY, seed=12)
    b = make_cell(BUSY.model_copy(update={"seed": 12}))
    for _ in range(3000):
        a.step()
        b.step()
    assert [c.as_dict() for c in a.cubes] == [c.as_dict() for c in b.cubes]
    assert a.belt_speed == b.belt_speed


def test_the_global_random_state_is_untouched(make_cell) -> None:
    np.random.seed(123)
    expected = np.random.random()
    np.random.seed(123)
    cell = make_cell(BUSY)
    for _ in range(500):
        cell.step()
    cell.read_camera()
    assert np.random.random() == expected
