"""Place's way to the container, its braking approach and its release (the reference c1)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from redcube.agents.a1 import control, grasp

DOWN = pin.rpy.rpyToMatrix(math.pi, 0, 0)  # gripper pointing down
X_0P = pin.SE3(np.eye(3), np.array([0.35, -0.15, 0.0]))  # the container's inside bottom
X_EP_d = pin.SE3(pin.rpy.rpyToMatrix(math.pi, 0, 0), np.array([0.0, 0.0, 0.25]))
RELEASE = X_0P * X_EP_d.inverse()  # the release pose in frame 0


def at(x: float, y: float, z: float) -> pin.SE3:
    return pin.SE3(DOWN, np.array([x, y, z]))


def carry(X_0E: pin.SE3, **params) -> tuple[np.ndarray, bool]:
    out = grasp.carry_over(X_0E.actInv(RELEASE), X_0E, **params)
    return (X_0E * out["target"]).translation, out["direct"]


def test_the_release_pose_is_where_the_container_and_the_desired_pose_put_it():
    np.testing.assert_allclose(RELEASE.translation, [0.35, -0.15, 0.25], atol=1e-12)


def test_a_cube_low_over_the_belt_is_lifted_straight_up_first():
    target, direct = carry(at(-0.30, 0.40, 0.13))
    np.testing.assert_allclose(target, [-0.30, 0.40, 0.30], atol=1e-12)
    assert not direct


def test_a_cube_is_raised_straight_up_to_near_safe_z_before_it_goes_sideways():
    """A slip while the cube is raised must drop it back onto the belt, not throw it."""
    for z in (0.20, 0.25, 0.27):
        target, _ = carry(at(-0.30, 0.40, z))
        np.testing.assert_allclose(target, [-0.30, 0.40, 0.30], atol=1e-12)
    target, _ = carry(at(-0.30, 0.40, 0.28))  # half way sideways 2 cm higher
    np.testing.assert_allclose(target, [0.025, 0.125, 0.30], atol=1e-12)


def test_at_the_way_s_height_it_travels_at_safe_z_towards_the_container():
    target, direct = carry(at(-0.30, 0.40, 0.295))
    np.testing.assert_allclose(target, [0.35, -0.15, 0.30], atol=1e-12)
    assert direct


def test_over_the_container_the_way_comes_down_in_a_funnel_onto_the_release_pose():
    target, _ = carry(at(0.37, -0.15, 0.30))  # 2 cm off horizontally
    np.testing.assert_allclose(target, [0.35, -0.15, 0.27], atol=1e-12)
    target, direct = carry(at(0.35, -0.15, 0.26))
    np.testing.assert_allclose(target, [0.35, -0.15, 0.25], atol=1e-12)
    assert direct
    # at the release height, 1 cm off: still all the way sideways (not blocked by low_z)
    target, direct = carry(at(0.36, -0.15, 0.25))
    np.testing.assert_allclose(target, [0.35, -0.15, 0.26], atol=1e-12)
    assert direct


def test_a_gripper_that_overshot_under_the_release_pose_beside_it_goes_back_to_it():
    """Seen on dense.yaml (two arms, seed 5): the arm, 2.3 cm beside the release pose and
    3.5 cm under it, was sent straight up (f 0 below the way's height less 3 cm), came down
    on the release pose, overshot again, and rose and fell so for 35 s without letting go.
    Over the release pose (within over_m / 2) the way goes to it however low the gripper is."""
    low = at(0.36, -0.167, 0.215)  # 2.0 cm off horizontally, 3.5 cm too low
    target, direct = carry(low)
    np.testing.assert_allclose(target[:2], low.translation[:2], atol=1e-12)  # straight up
    assert not direct
    s = float(np.linalg.norm(low.translation[:2] - RELEASE.translation[:2]))
    target, direct = carry(low, over_m=0.05)
    np.testing.assert_allclose(target, [0.35, -0.15, 0.25 + s], atol=1e-12)  # the funnel
    assert direct
    # farther off, the share sideways falls back to the height's: 0 at over_m
    target, _ = carry(at(0.35 + 0.0375, -0.15, 0.215), over_m=0.05)
    np.testing.assert_allclose(target[:2], [0.36875, -0.15], atol=1e-12)  # half way
    target, direct = carry(at(0.35 + 0.06, -0.15, 0.215), over_m=0.05)
    np.testing.assert_allclose(target[:2], [0.41, -0.15], atol=1e-12)
    assert not direct
    # and a cube on the belt is still lifted straight up first
    target, _ = carry(at(-0.30, 0.40, 0.13), over_m=0.05)
    np.testing.assert_allclose(target, [-0.30, 0.40, 0.30], atol=1e-12)


@pytest.mark.parametrize("over_m", [0.0, 0.05])
def test_the_target_changes_smoothly_with_the_gripper_s_height_and_position(over_m):
    """No switch: a gripper sagging or overshooting by a millimetre moves the target by
    about as much, never to a via point straight above it (which made it bob)."""
    rng = np.random.default_rng(3)
    for _ in range(2000):
        p = np.array([rng.uniform(-0.4, 0.5), rng.uniform(-0.3, 0.6), rng.uniform(0.12, 0.34)])
        if rng.random() < 0.3:  # many over the release pose
            p[:2] = RELEASE.translation[:2] + rng.uniform(-0.06, 0.06, size=2)
        dp = rng.normal(size=3)
        dp *= 0.001 / np.linalg.norm(dp)
        a, _ = carry(at(*p), over_m=over_m)
        b, _ = carry(at(*(p + dp)), over_m=over_m)
        # The share f of the way sideways grows by 1 per 2 cm of height: a 1 mm step moves
        # the target by about 1 mm (funnel) plus 1/20 of the horizontal distance s to go.
        s = float(np.linalg.norm(RELEASE.translation[:2] - p[:2]))
        assert np.linalg.norm(a - b) <= 0.0035 + 0.051 * s


def test_the_old_rise_first_rule_switched_at_the_boundary_where_the_new_way_does_not():
    from redcube.agents.a1 import tracking

    above, below = at(0.20, -0.10, 0.2905), at(0.20, -0.10, 0.2895)
    old = [
        (X * tracking.lift_first(X.actInv(RELEASE), X, safe_z=0.30)["target"]).translation
        for X in (above, below)
    ]
    assert np.linalg.norm(old[0] - old[1]) > 0.1  # the release pose, then straight up
    new = [carry(X)[0] for X in (above, below)]
    assert np.linalg.norm(new[0] - new[1]) < 0.01  # 1/20 of the 0.16 m to go, at most


def test_the_regulator_brakes_to_stop_at_the_target():
    far = pin.SE3(np.eye(3), np.array([0.5, 0.0, 0.0]))
    free = control.regulator(far, max_step_m=0.01, gain=0.7)
    braked = control.regulator(far, max_step_m=0.01, gain=0.7, brake_mps2=4.0, period_s=0.01)
    assert np.linalg.norm(free["motion"].translation) == pytest.approx(0.01)
    assert np.linalg.norm(braked["motion"].translation) == pytest.approx(0.01)
    near = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.02]))
    step = control.regulator(near, max_step_m=0.01, gain=0.7, brake_mps2=4.0, period_s=0.01)
    # sqrt(2 * 4 * 0.02) = 0.4 m/s: 4 mm in 10 ms, where gain alone gives 1 cm (capped)
    np.testing.assert_allclose(step["motion"].translation, [0.0, 0.0, 0.004], atol=1e-12)
    assert not step["arrived"]
    inside = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.0015]))
    done = control.regulator(inside, tolerance_m=0.002, tolerance_rad=0.035, brake_mps2=4.0)
    assert done["arrived"] and control.is_zero_motion(done["motion"])


def test_the_regulator_brakes_its_turn_too():
    """Seen on dense.yaml seed 5 (one arm and two): over the grid's first spot with its
    17th cube the arm's tilt swung +-0.07 rad at the full 0.03 rad a step (3 rad/s) while
    the gripper rose and fell through the release pose, never still within 5 mm of it, for
    up to 35 s. The turn brakes as the tip does: at most sqrt(2 alpha theta) per step."""
    tilt = pin.SE3(pin.rpy.rpyToMatrix(0.07, 0.0, 0.0), np.zeros(3))
    free = control.regulator(tilt, max_step_rad=0.03, gain=0.7, tolerance_rad=0.035)
    assert np.linalg.norm(pin.log3(free["motion"].rotation)) == pytest.approx(0.03)
    braked = control.regulator(
        tilt, max_step_rad=0.03, gain=0.7, tolerance_rad=0.035, brake_radps2=10.0, period_s=0.01
    )
    turn = pin.log3(braked["motion"].rotation)
    np.testing.assert_allclose(turn, [math.sqrt(2 * 10.0 * 0.07) * 0.01, 0, 0], atol=1e-12)
    small = pin.SE3(pin.rpy.rpyToMatrix(0.04, 0.0, 0.0), np.zeros(3))  # gain alone is slower
    slow = control.regulator(small, gain=0.1, tolerance_rad=0.035, brake_radps2=10.0)
    np.testing.assert_allclose(pin.log3(slow["motion"].rotation), [0.004, 0, 0], atol=1e-12)


def release(X_0E: pin.SE3, X_0E_prev: pin.SE3, releasing: bool = False) -> dict:
    return grasp.release(X_0E, X_0E_prev, X_0P, X_EP_d, releasing, 0.04, 0.08)


def test_the_fingers_open_only_when_the_arm_is_still_at_the_release_pose():
    still = release(at(0.351, -0.150, 0.252), at(0.351, -0.150, 0.2522))
    assert still == {"w_e": 0.08, "releasing_next": True}
    # passing through the release pose at 1.3 m/s (13 mm in the step): the cube is kept
    swinging = release(at(0.350, -0.150, 0.250), at(0.350, -0.150, 0.263))
    assert swinging == {"w_e": 0.04, "releasing_next": False}
    # still, but 1 cm off it (or tilted): kept
    assert not release(at(0.36, -0.15, 0.25), at(0.36, -0.15, 0.25))["releasing_next"]
    tilted = pin.SE3(pin.rpy.rpyToMatrix(math.pi - 0.1, 0, 0), np.array([0.35, -0.15, 0.25]))
    assert not release(tilted, tilted)["releasing_next"]


def test_the_release_latches_whatever_the_arm_does_next():
    away = release(at(0.30, -0.10, 0.30), at(0.29, -0.10, 0.30), releasing=True)
    assert away == {"w_e": 0.08, "releasing_next": True}


def test_a_cube_counts_as_released_once_the_fingers_are_open_not_before_nor_on_a_slip():
    opening = grasp.place_status(True, 0.06, 0.04, 0.08, n=3)
    assert opening == {"STATUS": "BUSY", "slipped": False, "n_next": 3}  # same spot still
    opened = grasp.place_status(True, 0.078, 0.04, 0.08, n=3)
    assert opened == {"STATUS": "FREE", "slipped": False, "n_next": 4}
    slip = grasp.place_status(False, 0.0405, 0.04, 0.08, n=3)
    assert slip == {"STATUS": "FREE", "slipped": True, "n_next": 3}


def test_each_cube_is_released_over_the_next_spot_then_the_first_again():
    spots = ((-0.1, -0.1), (0.1, 0.0), (0.0, 0.1))
    where = [grasp.release_spot(X_0P, n, spots=spots)["X_0P_n"].translation for n in range(4)]
    np.testing.assert_allclose(where[0], [0.25, -0.25, 0.0], atol=1e-12)
    np.testing.assert_allclose(where[1], [0.45, -0.15, 0.0], atol=1e-12)
    np.testing.assert_allclose(where[2], [0.35, -0.05, 0.0], atol=1e-12)
    np.testing.assert_allclose(where[3], where[0], atol=1e-12)
    turned = pin.SE3(pin.rpy.rpyToMatrix(0, 0, math.pi / 2), np.array([0.35, -0.15, 0.0]))
    np.testing.assert_allclose(  # the spots are in the container's own frame
        grasp.release_spot(turned, 1, spots=spots)["X_0P_n"].translation,
        [0.35, -0.05, 0.0],
        atol=1e-12,
    )
