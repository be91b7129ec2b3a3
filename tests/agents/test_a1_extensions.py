"""The c1 extension blocks (tracking, approach, grasp latches) on hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from redcube.agents.a1 import grasp, tracking

DOWN = pin.rpy.rpyToMatrix(math.pi, 0, 0)  # gripper pointing down, as at the arm's home
X_0C = pin.SE3(pin.rpy.rpyToMatrix(math.pi, 0, math.pi / 2), np.array([-0.25, 0.40, 0.55]))


def cube_in_camera(x: float, y: float, z: float = 0.125, yaw: float = 0.0) -> pin.SE3:
    return X_0C.actInv(pin.SE3(pin.rpy.rpyToMatrix(0, 0, yaw), np.array([x, y, z])))


def track(**kw):
    args = dict(
        X_0C=X_0C,
        X_CG=cube_in_camera(-0.3, 0.4),
        t_img=1.0,
        w=0.05,
        t=1.01,
        p=np.zeros(3),
        v=np.zeros(3),
        t_p=-1.0,
        w_f=0.0,
        yaw_f=0.0,
        n=0,
        closing=False,
    )
    args.update(kw)
    return tracking.track_cube(**args)


def state_of(out):
    """The track's state after a step, as the next step's inputs (memory carries it on)."""
    return dict(
        p=out["p_next"],
        v=out["v_next"],
        t_p=out["t_p_next"],
        w_f=out["w_next"],
        yaw_f=out["yaw_next"],
        n=out["n_next"],
    )


def test_first_measurement_starts_a_track_and_predicts_ahead_by_the_lead():
    out = track()
    assert out["n_next"] == 1 and out["t_p_next"] == 1.0 and out["w_next"] == 0.05
    np.testing.assert_allclose(out["p_next"], [-0.3, 0.4, 0.125], atol=1e-12)
    np.testing.assert_allclose(out["v_next"], 0.0)
    np.testing.assert_allclose(out["X_0G"].translation, [-0.3, 0.4, 0.125], atol=1e-12)
    np.testing.assert_allclose(
        (X_0C * out["X_CG_hat"]).translation, out["X_0G"].translation, atol=1e-12
    )


def test_second_measurement_gives_the_belt_velocity_and_the_prediction_moves_with_it():
    first = track()
    second = track(
        X_CG=cube_in_camera(-0.296, 0.4),
        t_img=1.04,
        t=1.05,
        **state_of(first),
    )
    np.testing.assert_allclose(second["v_next"], [0.1, 0.0, 0.0], atol=1e-9)
    # Predicted at t + lead = 1.06, 20 ms after the image: 2 mm further.
    np.testing.assert_allclose(second["X_0G"].translation, [-0.294, 0.4, 0.125], atol=1e-9)


def test_a_far_measurement_is_ignored_while_the_track_is_fresh_and_taken_when_stale():
    base = dict(p=np.array([-0.3, 0.4, 0.125]), v=np.array([0.1, 0, 0]), t_p=1.0, w_f=0.05, n=5)
    far = cube_in_camera(-0.45, 0.4)
    ignored = track(X_CG=far, t_img=1.04, t=1.05, **base)
    assert ignored["n_next"] == 5 and ignored["t_p_next"] == 1.0
    taken = track(X_CG=far, t_img=1.5, t=1.51, **base)
    assert taken["n_next"] == 1
    np.testing.assert_allclose(taken["p_next"], [-0.45, 0.4, 0.125], atol=1e-12)


def test_another_cube_far_off_starts_the_track_again_only_after_the_longer_wait():
    """A cube hidden under the arm coming down on it: the camera reports the next cube
    upstream (0.27 m behind the prediction), which a track of three or more measurements
    takes only after `other_stale_s`; a measurement 3.5 cm behind the prediction (the belt
    stopped) still starts it again after `stale_s`, as before."""
    base = dict(p=np.array([-0.12, 0.4, 0.125]), v=np.array([0.1, 0, 0]), t_p=1.0, w_f=0.05, n=9)
    params = dict(stale_s=0.3, other_m=0.08, other_stale_s=0.8)
    upstream = cube_in_camera(-0.39 + 0.1 * 0.32, 0.38)  # 0.27 m behind, 0.32 s on
    kept = track(X_CG=upstream, t_img=1.32, t=1.33, **base, **params)
    assert kept["n_next"] == 9 and kept["t_p_next"] == 1.0  # coasting on
    np.testing.assert_allclose(kept["X_0G"].translation, [-0.12 + 0.1 * 0.34, 0.4, 0.125])
    taken = track(X_CG=upstream, t_img=1.84, t=1.85, **base, **params)
    assert taken["n_next"] == 1  # then the other cube
    stopped = cube_in_camera(-0.12 + 0.1 * 0.32 - 0.035, 0.4)
    assert track(X_CG=stopped, t_img=1.32, t=1.33, **base, **params)["n_next"] == 1
    young = dict(base, n=2)  # a young track is no evidence of a cube riding the belt
    assert track(X_CG=upstream, t_img=1.32, t=1.33, **young, **params)["n_next"] == 1
    # without other_m (its default), the far cube is taken after stale_s
    assert track(X_CG=upstream, t_img=1.32, t=1.33, **base, stale_s=0.3)["n_next"] == 1


def test_closing_coasts_the_track():
    base = dict(
        p=np.array([-0.3, 0.4, 0.125]),
        v=np.array([0.1, 0, 0]),
        t_p=1.0,
        w_f=0.05,
        n=5,
        closing=True,
    )
    out = track(X_CG=cube_in_camera(-0.29, 0.41), t_img=1.04, t=1.2, **base)
    assert out["t_p_next"] == 1.0
    np.testing.assert_allclose(out["X_0G"].translation, [-0.3 + 0.1 * 0.21, 0.4, 0.125], atol=1e-9)


@pytest.mark.parametrize("yaw_deg", [0, 30, 44, 46, 80, 120, -100])
def test_pose_error_mod90_takes_the_nearest_of_the_four_grasps(yaw_deg):
    X_EG_d = pin.SE3(pin.rpy.rpyToMatrix(math.pi, 0, 0), np.zeros(3))
    X_EG = pin.SE3(pin.rpy.rpyToMatrix(math.pi, 0, math.radians(yaw_deg)), np.array([0.01, 0, 0]))
    error = tracking.pose_error_mod90(X_EG, X_EG_d)["error"]
    angle = math.degrees(np.linalg.norm(pin.log3(error.rotation)))
    folded = (yaw_deg + 45) % 90 - 45
    assert angle == pytest.approx(abs(folded), abs=1e-6)


def test_approach_stays_high_until_over_the_cube_then_comes_down():
    X_0E = pin.SE3(DOWN, np.array([0.0, 0.4, 0.3]))
    to_grasp = X_0E.actInv(pin.SE3(DOWN, np.array([0.1, 0.4, 0.125])))
    far = tracking.approach_from_above(
        to_grasp, X_0E, hover_m=0.1, slope=2.0, yaw_slope_m_per_rad=0.2
    )
    assert not far["aligned"]
    np.testing.assert_allclose((X_0E * far["target"]).translation, [0.1, 0.4, 0.225], atol=1e-12)
    near_E = pin.SE3(DOWN, np.array([0.1 - 0.01, 0.4, 0.2]))
    near = tracking.approach_from_above(
        near_E.actInv(pin.SE3(DOWN, np.array([0.1, 0.4, 0.125]))),
        near_E,
        hover_m=0.1,
        slope=2.0,
        yaw_slope_m_per_rad=0.2,
    )
    np.testing.assert_allclose((near_E * near["target"]).translation, [0.1, 0.4, 0.145], atol=1e-12)
    above = pin.SE3(DOWN, np.array([0.1, 0.4, 0.2]))
    over = tracking.approach_from_above(
        above.actInv(pin.SE3(DOWN, np.array([0.1, 0.4, 0.125]))), above
    )
    assert over["aligned"]


def test_lift_first_goes_straight_up_before_travelling():
    X_0E = pin.SE3(DOWN, np.array([-0.3, 0.4, 0.125]))
    error = X_0E.actInv(pin.SE3(DOWN, np.array([0.35, -0.15, 0.25])))
    out = tracking.lift_first(error, X_0E, safe_z=0.3, near_m=0.05)
    assert not out["direct"]
    np.testing.assert_allclose((X_0E * out["target"]).translation, [-0.3, 0.4, 0.3], atol=1e-12)
    high = pin.SE3(DOWN, np.array([-0.3, 0.4, 0.31]))
    assert tracking.lift_first(high.actInv(pin.SE3(DOWN, np.array([0.35, -0.15, 0.25]))), high)[
        "direct"
    ]


def test_tracking_regulator_saturates_feeds_forward_and_arrives_only_at_the_grasp():
    X_0E = pin.SE3(DOWN, np.array([0.0, 0.4, 0.2]))
    big = pin.SE3(np.eye(3), np.array([0.05, 0.0, 0.0]))
    out = tracking.tracking_regulator(big, np.zeros(3), X_0E, aligned=False)
    assert np.linalg.norm(out["motion"].translation) == pytest.approx(0.01) and not out["arrived"]
    still = tracking.tracking_regulator(
        pin.SE3.Identity(), np.array([0.1, 0, 0]), X_0E, aligned=True, period_s=0.01
    )
    # The belt's 1 mm per step along world x is x in the gripper frame too (R = diag(1,-1,-1)).
    np.testing.assert_allclose(still["motion"].translation, [0.001, 0, 0], atol=1e-12)
    assert still["arrived"]
    assert not tracking.tracking_regulator(pin.SE3.Identity(), np.zeros(3), X_0E, aligned=False)[
        "arrived"
    ]


def test_tracking_regulator_brakes_its_feedback_to_stop_at_the_grasp_and_keeps_the_belt_s():
    """An arm that lags its command came down on the cube at 1 m/s and overshot the grasp
    height (a Panda, by 2 cm, onto the belt): the feedback is at most sqrt(2 a d) per step,
    the belt's feed-forward on top."""
    X_0E = pin.SE3(DOWN, np.array([0.0, 0.4, 0.2]))
    far = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.5]))
    out = tracking.tracking_regulator(far, np.zeros(3), X_0E, aligned=False, brake_mps2=10.0)
    assert np.linalg.norm(out["motion"].translation) == pytest.approx(0.01)  # still capped
    near = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.02]))
    free = tracking.tracking_regulator(near, np.zeros(3), X_0E, aligned=False)
    assert free["motion"].translation[2] == pytest.approx(0.01)  # gain 0.6 of 2 cm, capped
    braked = tracking.tracking_regulator(near, np.zeros(3), X_0E, aligned=False, brake_mps2=10.0)
    # sqrt(2 * 10 * 0.02) = 0.632 m/s: 6.3 mm in 10 ms
    np.testing.assert_allclose(
        braked["motion"].translation, [0, 0, math.sqrt(0.4) * 0.01], atol=1e-12
    )
    belt = tracking.tracking_regulator(
        near, np.array([0.1, 0, 0]), X_0E, aligned=False, brake_mps2=10.0
    )
    np.testing.assert_allclose(
        belt["motion"].translation, [0.001, 0, math.sqrt(0.4) * 0.01], atol=1e-12
    )
    close = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.001]))  # gain alone is slower here
    np.testing.assert_allclose(
        tracking.tracking_regulator(close, np.zeros(3), X_0E, aligned=False, brake_mps2=10.0)[
            "motion"
        ].translation,
        [0, 0, 0.0006],
        atol=1e-12,
    )


def test_around_the_base_turns_by_at_most_the_step_and_keeps_its_distance():
    X_0E = pin.SE3(DOWN, np.array([0.35, -0.15, 0.25]))
    goal = pin.SE3(DOWN, np.array([-0.3, 0.4, 0.2]))
    out = tracking.around_the_base(
        X_0E.actInv(goal), X_0E, True, max_turn_rad=0.35, r_min=0.3, z_min=0.25
    )
    assert not out["direct_next"]
    way = (X_0E * out["routed"]).translation
    turn = math.atan2(way[1], way[0]) - math.atan2(-0.15, 0.35)
    assert turn == pytest.approx(0.35, abs=1e-9)
    assert math.hypot(way[0], way[1]) >= 0.3 and way[2] == pytest.approx(0.25)
    close = pin.SE3(DOWN, np.array([0.30, -0.10, 0.25]))
    same = tracking.around_the_base(X_0E.actInv(close), X_0E, True)
    assert same["direct_next"] and same["routed"].isApprox(X_0E.actInv(close))


def test_around_the_base_never_turns_through_the_azimuth_behind_the_arm():
    # from the container's spot farthest round (azimuth -46 deg) to a cube at the view's
    # upstream end (137 deg): 183 deg counter-clockwise, by the belt's side and the
    # container's, not 177 deg clockwise behind the arm
    X_0E = pin.SE3(DOWN, np.array([0.245, -0.255, 0.25]))
    cube = pin.SE3(DOWN, np.array([-0.386, 0.356, 0.2]))
    out = tracking.around_the_base(X_0E.actInv(cube), X_0E, True, max_turn_rad=0.35)
    way = (X_0E * out["routed"]).translation
    turn = math.atan2(way[1], way[0]) - math.atan2(-0.255, 0.245)
    assert turn == pytest.approx(0.35, abs=1e-9)
    # and back: clockwise, the same side
    back = tracking.around_the_base(cube.actInv(X_0E), cube, True, max_turn_rad=0.35)
    way = (cube * back["routed"]).translation
    assert math.atan2(way[1], way[0]) - math.atan2(0.356, -0.386) == pytest.approx(-0.35)


def test_grip_latches_and_status_waits_for_the_fingers_to_stall_on_the_cube():
    assert grasp.grip(False, False, 0.05, 0.01, 0.08) == {"w_e": 0.08, "closing_next": False}
    assert grasp.grip(True, False, 0.05, 0.01, 0.08) == {"w_e": 0.04, "closing_next": True}
    assert grasp.grip(False, True, 0.05, 0.01, 0.08)["w_e"] == 0.04
    X_0G = pin.SE3(np.eye(3), np.array([-0.2, 0.4, 0.125]))
    common = dict(w=0.05, k=0.01, t=2.0, t_p=1.9, X_0G=X_0G, n=4)
    moving = grasp.pick_status(True, 0.06, 0.062, **common)
    assert moving["STATUS"] == "FREE" and not moving["give_up"] and moving["closing_after"]
    held = grasp.pick_status(True, 0.0499, 0.0500, **common)
    assert held["STATUS"] == "BUSY" and not held["give_up"]
    empty = grasp.pick_status(True, 0.0405, 0.0410, **common)
    assert (
        empty["STATUS"] == "FREE"
        and empty["give_up"]
        and not empty["closing_after"]
        and empty["n_after"] == 0
    )
    lost = grasp.pick_status(False, 0.08, 0.08, **{**common, "t": 3.5})
    assert lost["give_up"]
    gone = grasp.pick_status(
        False, 0.08, 0.08, **{**common, "X_0G": pin.SE3(np.eye(3), np.array([0.5, 0.4, 0.1]))}
    )
    assert gone["give_up"]


def test_place_status_waits_for_open_fingers_or_sees_a_slip():
    assert grasp.place_status(True, 0.06, 0.04, 0.08)["STATUS"] == "BUSY"
    assert grasp.place_status(True, 0.078, 0.04, 0.08)["STATUS"] == "FREE"
    assert grasp.place_status(False, 0.05, 0.04, 0.08)["STATUS"] == "BUSY"
    assert grasp.place_status(False, 0.0405, 0.04, 0.08)["slipped"]


def test_predict_gripper_adds_the_command_in_flight():
    X_0E = pin.SE3(DOWN, np.array([0.0, 0.4, 0.3]))
    u = pin.SE3(np.eye(3), np.array([0.01, 0, 0]))
    np.testing.assert_allclose(
        grasp.predict_gripper(X_0E, u)["X_0E_hat"].translation, [0.01, 0.4, 0.3]
    )


def test_a_partly_hidden_cube_is_not_trusted_once_the_track_is_established():
    """The gripper arriving over the cube hides part of its top face: the measurement shifts
    by millimetres and shrinks; it must not bend the track (it once gave an 18 mm grasp)."""
    base = dict(
        p=np.array([-0.3767, 0.4, 0.125]),
        v=np.array([0.094, 0, 0]),
        t_p=2.2,
        w_f=0.0422,
        yaw_f=0.1,
        n=4,
    )
    shifted = track(
        X_CG=cube_in_camera(-0.3767, 0.4029, yaw=0.3), w=0.0384, t_img=2.24, t=2.25, **base
    )
    assert shifted["n_next"] == 4 and shifted["t_p_next"] == 2.2 and shifted["yaw_next"] == 0.1
    np.testing.assert_allclose(shifted["v_next"], [0.094, 0, 0])
    good = track(
        X_CG=cube_in_camera(-0.3729, 0.4001, yaw=0.11), w=0.0421, t_img=2.24, t=2.25, **base
    )
    assert good["n_next"] == 5 and good["yaw_next"] == pytest.approx(0.11)


def test_the_speed_is_estimated_along_the_belt_only():
    first = track(X_CG=cube_in_camera(-0.3, 0.4))
    second = track(
        X_CG=cube_in_camera(-0.296, 0.401),
        t_img=1.04,
        t=1.04,
        p=first["p_next"],
        v=first["v_next"],
        t_p=1.0,
        w_f=0.05,
        yaw_f=0.0,
        n=1,
    )
    np.testing.assert_allclose(second["v_next"], [0.1, 0.0, 0.0], atol=1e-9)


def test_clear_the_view_sends_a_gripper_over_the_camera_s_view_to_the_waiting_pose():
    wait = pin.SE3(DOWN, np.array([-0.05, 0.40, 0.30]))
    over_belt = pin.SE3(DOWN, np.array([-0.26, 0.41, 0.25]))
    error = tracking.clear_the_view(X_0E=over_belt, X_0W=wait)["error"]
    assert np.allclose((over_belt * error).translation, wait.translation)
    over_bin = pin.SE3(DOWN, np.array([0.35, -0.15, 0.25]))  # after a Place: hold still
    assert tracking.clear_the_view(X_0E=over_bin, X_0W=wait)["error"].isIdentity()
    at_wait = tracking.clear_the_view(X_0E=wait, X_0W=wait)["error"]  # there: stays
    assert np.allclose(at_wait.translation, 0.0) and np.allclose(at_wait.rotation, np.eye(3))


def test_a_young_track_that_would_rush_along_starts_again():
    """A cube falling back onto the belt seems to rush along as it falls: the track restarts
    from the newer measurement instead of taking up a speed the belt never has."""
    first = track(restart_speed=0.15)
    rushing = dict(
        X_CG=cube_in_camera(-0.292, 0.4),  # 8 mm in 40 ms: 0.2 m/s
        t_img=1.04,
        t=1.05,
        **state_of(first),
    )
    again = track(restart_speed=0.15, **rushing)
    assert again["n_next"] == 1 and again["t_p_next"] == 1.04
    np.testing.assert_allclose(again["v_next"], 0.0)
    np.testing.assert_allclose(again["p_next"], [-0.292, 0.4, 0.125], atol=1e-12)
    kept = track(**rushing)  # without the limit: the speed is taken (clipped to max_speed)
    assert kept["n_next"] == 2
    np.testing.assert_allclose(kept["v_next"], [0.2, 0.0, 0.0], atol=1e-9)


def test_a_grasp_stalled_on_something_wider_than_the_cube_is_given_up_in_time():
    X_0G = pin.SE3(np.eye(3), np.array([-0.2, 0.4, 0.125]))
    common = dict(w=0.054, k=0.01, t_p=10.0, X_0G=X_0G, n=4, stuck_after_s=2.0)
    corner = dict(closing=True, w_c=0.0591, w_c_prev=0.0591)  # pressing on a corner
    waiting = grasp.pick_status(**corner, t=11.5, **common)
    assert waiting["STATUS"] == "FREE" and not waiting["give_up"] and waiting["closing_after"]
    stuck = grasp.pick_status(**corner, t=12.1, **common)
    assert stuck["give_up"] and not stuck["closing_after"] and stuck["n_after"] == 0
    held = grasp.pick_status(True, 0.0541, 0.0541, t=12.1, **common)  # a grasp still holds
    assert held["STATUS"] == "BUSY" and not held["give_up"]


def test_a_young_track_whose_cube_shrinks_starts_again():
    """A cube falling back onto the belt looks bigger the higher it is: a young track whose
    next measurement is more than restart_w_m narrower starts again from it."""
    first = track(w=0.070, restart_w_m=0.002)
    falling = dict(
        X_CG=cube_in_camera(-0.298, 0.4),  # 2 mm in 40 ms: a speed the belt may have
        t_img=1.04,
        t=1.05,
        w=0.064,
        **state_of(first),
    )
    again = track(restart_w_m=0.002, **falling)
    assert again["n_next"] == 1 and again["t_p_next"] == 1.04 and again["w_next"] == 0.064
    riding = track(restart_w_m=0.002, **{**falling, "w": 0.0695})  # within the limit: kept
    assert riding["n_next"] == 2
    assert track(**falling)["n_next"] == 2  # without the limit the width is averaged in


def test_settle_first_holds_pick_back_until_the_track_has_enough_measurements():
    wait = pin.SE3(DOWN, np.array([-0.05, 0.40, 0.30]))
    over_belt = pin.SE3(DOWN, np.array([-0.26, 0.41, 0.25]))
    to_cube = pin.SE3(np.eye(3), np.array([0.0, 0.01, 0.12]))
    v = np.array([0.08, 0.0, 0.0])
    common = dict(target=to_cube, aligned=True, v=v, X_0W=wait, settle_n=4)
    young = tracking.settle_first(n=3, X_0E=over_belt, **common)
    assert np.allclose((over_belt * young["settled"]).translation, wait.translation)
    assert not young["settled_aligned"] and np.allclose(young["settled_v"], 0.0)
    over_bin = pin.SE3(DOWN, np.array([0.35, -0.15, 0.25]))  # outside the view: hold still
    assert tracking.settle_first(n=1, X_0E=over_bin, **common)["settled"].isIdentity()
    settled = tracking.settle_first(n=4, X_0E=over_belt, **common)
    assert settled["settled"] == to_cube and settled["settled_aligned"]
    np.testing.assert_allclose(settled["settled_v"], v)
