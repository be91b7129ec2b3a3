"""The coordination blocks of specs/two_arms.yaml on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from redcube.agents.a1.coordination import claim_in_world, give_up_yielded, yield_to_claim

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


def decide(x_w: float, **kw) -> bool:
    args = dict(
        closing=False,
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
    return yield_to_claim(**args)["yielded"]


def test_a_cube_near_the_claimed_one_is_yielded() -> None:
    # the claimed cube was at 0.30 at 9.5 s, at 0.1 m/s, claimed until 9.99 s: at 0.349
    assert decide(0.59) and decide(0.349)  # 0.241 m on, and the claimed cube itself


def test_a_cube_beyond_the_clearance_is_free() -> None:
    assert not decide(0.61)


def test_a_claim_no_longer_sent_stays_where_it_was_last_sent() -> None:
    # claimed at 0.30 at 9.5 s, last sent at 9.5 s (a1 then grasped it): still at 0.30
    assert decide(0.54, t_sent=9.5) and not decide(0.56, t_sent=9.5)


def test_a_stale_claim_holds_nothing_back() -> None:
    assert not decide(0.45, t_sent=8.9)  # sent 1.1 s ago
    assert decide(0.45, t_sent=9.0)  # 1.0 s ago: still held


def test_a_cube_upstream_of_the_agent_s_part_of_the_belt_is_yielded() -> None:
    assert decide(0.65, t_sent=0.0, region_start_m=0.70)  # no claim, but not yet a2's
    assert not decide(0.71, t_sent=0.0, region_start_m=0.70)


def test_fingers_closing_on_the_cube_are_never_stopped() -> None:
    assert not decide(0.45, closing=True, region_start_m=0.70)


def test_a_yielded_cube_is_given_up_and_its_track_forgotten() -> None:
    assert give_up_yielded(give_up=False, closing=False, n=4, yielded=True) == {
        "give_up_k": True,
        "closing_k": False,
        "n_k": 0,
    }
    assert give_up_yielded(give_up=False, closing=True, n=4, yielded=False) == {
        "give_up_k": False,
        "closing_k": True,
        "n_k": 4,
    }
