"""keep_clear_of_neighbours: the approach's target kept from sweeping the fingers through
the cubes around the one picked (hand-computed cases)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from redcube.agents.a1 import tracking

DOWN = pin.rpy.rpyToMatrix(math.pi, 0, 0)  # gripper pointing down
GRASP = np.array([-0.20, 0.40, 0.125])  # a 50 mm cube's centre on the belt (top at 0.10 m)


def clear(X_0E: pin.SE3, target_0: np.ndarray, aligned: bool = True, **kw) -> dict:
    """The block with the grasp at GRASP and the approach's target at `target_0` (frame 0)."""
    args = dict(
        target=X_0E.actInv(pin.SE3(DOWN, target_0)),
        aligned=aligned,
        error=X_0E.actInv(pin.SE3(DOWN, GRASP)),
        X_0E=X_0E,
        t=5.0,
        t_p=4.9,
        n=10,
        closing=False,
    )
    args.update(kw)
    out = tracking.keep_clear_of_neighbours(**args)
    return {"held_0": (X_0E * out["held"]).translation, "aligned": out["held_aligned"]}


def test_a_seen_cube_s_approach_passes_unchanged():
    X_0E = pin.SE3(DOWN, GRASP + [0.005, 0.0, 0.01])
    out = clear(X_0E, GRASP)
    np.testing.assert_allclose(out["held_0"], GRASP, atol=1e-12)
    assert out["aligned"]


def test_a_cube_unseen_longer_than_a_grasp_takes_is_held_above_not_followed_low():
    X_0E = pin.SE3(DOWN, GRASP + [0.005, 0.0, 0.01])
    out = clear(X_0E, GRASP, t_p=4.5, unseen_s=0.4, hover_m=0.10)
    np.testing.assert_allclose(out["held_0"], GRASP + [0, 0, 0.10], atol=1e-12)
    assert not out["aligned"]
    # just within the time a grasp takes: the grasp pose itself
    assert clear(X_0E, GRASP, t_p=4.65, unseen_s=0.4)["aligned"]
    # a track too young for settle_first keeps settle_first's target
    young = clear(X_0E, GRASP, t_p=4.5, n=2, n_min=4, unseen_s=0.4)
    np.testing.assert_allclose(young["held_0"], GRASP, atol=1e-12)


def test_low_over_the_belt_it_rises_before_it_crosses_to_a_target_far_along():
    # the track started again on a cube 0.12 m upstream; the cone raised the target
    X_0E = pin.SE3(DOWN, np.array([-0.08, 0.40, 0.12]))
    far = GRASP + [0.0, 0.0, 0.10]
    out = clear(X_0E, far, aligned=False, clear_z=0.20, near_m=0.05)
    np.testing.assert_allclose(out["held_0"], [-0.08, 0.40, 0.225], atol=1e-12)
    assert not out["aligned"]
    # once clear of the cubes it goes there
    high = pin.SE3(DOWN, np.array([-0.08, 0.40, 0.195]))
    np.testing.assert_allclose(clear(high, far, aligned=False)["held_0"], far, atol=1e-12)
    # near the target it does not rise (the final descent)
    near = pin.SE3(DOWN, GRASP + [0.03, 0.0, 0.02])
    np.testing.assert_allclose(clear(near, GRASP)["held_0"], GRASP, atol=1e-12)


def test_closing_fingers_keep_the_grasp_whatever_the_track():
    X_0E = pin.SE3(DOWN, GRASP + [0.001, 0.0, 0.0])
    out = clear(X_0E, GRASP, t_p=3.0, closing=True)
    np.testing.assert_allclose(out["held_0"], GRASP, atol=1e-12)
    assert out["aligned"]


def test_a_cube_with_a_long_track_is_followed_down_unseen():
    """A track of n_trusted measurements or more: its cube rode the belt in view, and was
    lost to sight behind the arm or past the view's end; the gripper is not held above it."""
    X_0E = pin.SE3(DOWN, GRASP + [0.005, 0.0, 0.01])
    trusted = clear(X_0E, GRASP, t_p=4.5, n=21, n_min=4, n_trusted=10, unseen_s=0.4)
    np.testing.assert_allclose(trusted["held_0"], GRASP, atol=1e-12)
    assert trusted["aligned"]
    short = clear(X_0E, GRASP, t_p=4.5, n=9, n_min=4, n_trusted=10, unseen_s=0.4)
    np.testing.assert_allclose(short["held_0"], GRASP + [0, 0, 0.10], atol=1e-12)
