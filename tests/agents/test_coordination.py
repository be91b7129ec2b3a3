"""The coordination blocks of specs/two_arms.yaml on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from redcube.agents.a1.coordination import claim_in_world, yield_to_claim

A2_BASE = {"xyz": [0.9, 0.0, 0.0], "rpy": [0, 0, 0]}


def test_a_claim_is_the_track_in_the_world_frame() -> None:
    out = claim_in_world(
        p=np.array([0.1, 0.4, 0.12]), v=np.array([0.1, 0.0, 0.0]), t_p=3.0, t=3.2, T_W_0=A2_BASE
    )
    assert out["p_W"] == pytest.approx([1.0, 0.4, 0.12])
    assert out["v_W"] == pytest.approx([0.1, 0.0, 0.0])
    assert (out["t_W"], out["t_sent"]) == (3.0, 3.2)
    turned = {"xyz": [0.0, 0.0, 0.0], "rpy": [0, 0, np.pi]}  # a frame turned half round
    out = claim_in_world(
        p=np.array([0.1, 0.4, 0.0]), v=np.array([0.1, 0, 0]), t_p=0, t=0, T_W_0=turned
    )
    assert out["p_W"] == pytest.approx([-0.1, -0.4, 0.0]) and out["v_W"] == pytest.approx(
        [-0.1, 0, 0]
    )


def cube(x_w: float) -> pin.SE3:
    """a2's cube predicted now, in a2's frame 0 (its base 0.9 m along the belt)."""
    return pin.SE3(np.eye(3), np.array([x_w - 0.9, 0.4, 0.12]))


def decide(x_w: float, **kw) -> dict:
    args = dict(
        give_up=False,
        closing=False,
        n=5,
        X_0G=cube(x_w),
        t=10.0,
        p_k=np.array([0.30, 0.4, 0.12]),
        v_k=np.array([0.1, 0.0, 0.0]),
        t_k=9.5,
        t_sent=9.99,
        T_W_0=A2_BASE,
        clearance_m=0.25,
        hold_s=1.0,
    )
    args.update(kw)
    return yield_to_claim(**args)


def test_a_cube_near_the_claimed_one_is_given_up() -> None:
    # the claimed cube was at 0.30 at 9.5 s, at 0.1 m/s: at 0.35 now
    assert decide(0.55) == {"give_up_k": True, "closing_k": False, "n_k": 0}
    assert decide(0.35)["give_up_k"]  # the claimed cube itself


def test_a_cube_beyond_the_clearance_is_free() -> None:
    assert decide(0.61) == {"give_up_k": False, "closing_k": False, "n_k": 5}


def test_a_claim_no_longer_sent_stays_where_it_was_last_sent() -> None:
    # claimed at 0.30 at 9.5 s, last sent at 9.5 s (a1 then grasped it): still at 0.30
    assert decide(0.54, t_sent=9.5)["give_up_k"]
    assert not decide(0.56, t_sent=9.5)["give_up_k"]


def test_a_stale_claim_holds_nothing_back() -> None:
    assert not decide(0.45, t_sent=8.9)["give_up_k"]  # sent 1.1 s ago
    assert decide(0.45, t_sent=9.0)["give_up_k"]  # 1.0 s ago: still held


def test_fingers_closing_on_the_cube_are_never_stopped() -> None:
    assert decide(0.45, closing=True) == {"give_up_k": False, "closing_k": True, "n_k": 5}


def test_a_pick_already_given_up_stays_given_up() -> None:
    assert decide(0.9, give_up=True, n=0) == {"give_up_k": True, "closing_k": False, "n_k": 0}
