"""Extensions of c1 the seed leaves open: tracking the moving cube and approaching it safely.

The seed's Pick servos the gripper onto the cube's last measured pose. On a belt the cube
keeps moving (up to 4 mm between camera frames) and the gripper hides it near the grasp, so
c1 keeps a track of the cube in frame 0 — position, belt velocity, width, yaw, all from the
camera alone — and predicts where the cube is at each control step. The approach keeps the
fingers above a cone around the grasp pose, so they come down only once aligned, and never
sweep through the cube or the belt.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pinocchio as pin

from redcube.agents.a1.control import stopping_step
from redcube.blocks import transition_block

_Z = np.array([0.0, 0.0, 1.0])


def _yaw(rotation: np.ndarray) -> float:
    return math.atan2(rotation[1, 0], rotation[0, 0])


@transition_block(
    reads={
        "X_0C": "pose",
        "X_CG": "pose",
        "t_img": "float",
        "w": "float",
        "t": "float",
        "p": "vector[3]",
        "v": "vector[3]",
        "t_p": "float",
        "w_f": "float",
        "yaw_f": "float",
        "n": "int",
        "closing": "bool",
    },
    writes={
        "p_next": "vector[3]",
        "v_next": "vector[3]",
        "t_p_next": "float",
        "w_next": "float",
        "yaw_next": "float",
        "n_next": "int",
        "X_0G": "pose",
        "X_CG_hat": "pose",
    },
    params=(
        "belt_direction",
        "gain_v",
        "gate_m",
        "outlier_m",
        "outlier_w_m",
        "stale_s",
        "lead_s",
        "max_speed",
        "restart_speed",
        "restart_w_m",
        "other_m",
        "other_stale_s",
    ),
    latex=r"{}^{0}_{G}\hat T(t) = \mathrm{track}\left({}^{0}T_{C}\,{}^{C}_{G}T_c,\ t_{img}\right)",
)
def track_cube(
    X_0C: pin.SE3,
    X_CG: pin.SE3,
    t_img: float,
    w: float,
    t: float,
    p: np.ndarray,
    v: np.ndarray,
    t_p: float,
    w_f: float,
    yaw_f: float,
    n: int,
    closing: bool,
    belt_direction: tuple[float, float, float] = (1.0, 0.0, 0.0),
    gain_v: float = 0.3,
    gate_m: float = 0.03,
    outlier_m: float = 0.0025,
    outlier_w_m: float = 0.002,
    stale_s: float = 0.3,
    lead_s: float = 0.01,
    max_speed: float = 0.2,
    restart_speed: float = math.inf,
    restart_w_m: float = math.inf,
    other_m: float = math.inf,
    other_stale_s: float = 0.0,
) -> dict[str, object]:
    """Fold a new camera measurement into the cube's track and predict its pose now + lead.

    The prediction is given in frame 0 (`X_0G`) and in the camera frame (`X_CG_hat`), the
    latter standing in for the seed's `^C_G T_c` in the object-in-gripper block.

    A measurement is new when its image time is later than the track's. The first one starts
    a track. Later ones are judged against the prediction: farther than `gate_m` is another
    cube (ignored unless the track has had nothing for `stale_s`); once the track has three
    measurements, one off by more than `outlier_m` in position or `outlier_w_m` in width is
    a cube partly hidden by the arriving gripper, and ignored; before that, one that would
    give a speed over `restart_speed`, or whose width differs from the track's by more than
    `restart_w_m`, starts the track again (the first was not of a cube riding the belt: a
    cube falling back onto it looks bigger and farther from the camera's axis the higher it
    is, so it seems to rush along and to shrink as it falls); the rest correct position,
    width, yaw and — along the belt's known direction, filtered by `gain_v` — the speed,
    limited to `max_speed`. A measurement farther than `other_m` from the prediction of a
    track of three or more is of another cube, not of this one on a belt that changed speed
    (the belt stopping for `stale_s` puts the cube 3 cm behind its prediction, not 8): it
    starts the track again only once the track has had nothing for `other_stale_s`. The
    camera loses the tracked cube under the arm coming down on it, and a track started
    again on the next cube upstream after `stale_s` took the arm away from its cube, which
    rode on past it.
    Once the gripper closes the track is coasted.
    """
    along = np.asarray(belt_direction, dtype=float)
    along = along / np.linalg.norm(along)
    X_0G_meas = X_0C * X_CG
    state = (np.array(p), np.array(v), t_p, w_f, yaw_f, n)
    if t_img > t_p and not closing:
        state = _fold(
            state,
            X_0G_meas,
            t_img,
            w,
            along,
            gain_v,
            gate_m,
            outlier_m,
            outlier_w_m,
            stale_s,
            max_speed,
            restart_speed,
            restart_w_m,
            other_m,
            other_stale_s,
        )
    p_next, v_next, t_next, w_next, yaw_next, n_next = state
    position = p_next + v_next * (t + lead_s - t_next)
    X_0G = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw_next), position)
    return {
        "p_next": p_next,
        "v_next": v_next,
        "t_p_next": float(t_next),
        "w_next": float(w_next),
        "yaw_next": float(yaw_next),
        "n_next": int(n_next),
        "X_0G": X_0G,
        "X_CG_hat": X_0C.actInv(X_0G),
    }


def _fold(
    state: tuple,
    X_0G_meas: pin.SE3,
    t_img: float,
    w: float,
    along: np.ndarray,
    gain_v: float,
    gate_m: float,
    outlier_m: float,
    outlier_w_m: float,
    stale_s: float,
    max_speed: float,
    restart_speed: float = math.inf,
    restart_w_m: float = math.inf,
    other_m: float = math.inf,
    other_stale_s: float = 0.0,
) -> tuple:
    p, v, t_p, w_f, yaw_f, n = state
    measured = X_0G_meas.translation.copy()
    yaw = _yaw(X_0G_meas.rotation)
    jump = float(np.linalg.norm(measured - (p + v * (t_img - t_p))))
    restart = (measured, np.zeros(3), t_img, w, yaw, 1)
    unseen = t_img - t_p
    if n == 0 or (jump > gate_m and unseen > stale_s):
        if n >= 3 and jump > other_m and unseen <= other_stale_s:
            return state  # another cube, while this one is hidden
        return restart
    if jump > gate_m or (n >= 3 and (jump > outlier_m or abs(w - w_f) > outlier_w_m)):
        return state
    dt = t_img - t_p
    speed = float(along @ (measured - p)) / dt if dt > 0 else float(along @ v)
    if n < 3 and (abs(speed) > restart_speed or abs(w - w_f) > restart_w_m):
        return restart  # the first was not of a cube riding the belt
    speed = min(max(speed, -max_speed), max_speed)
    raw_v = speed * along
    v_next = v + gain_v * (raw_v - v) if n > 1 else raw_v
    w_next = w_f + (w - w_f) / min(n + 1, 10)
    return measured, v_next, t_img, w_next, yaw, n + 1


@transition_block(
    reads={"X_current": "pose", "X_desired": "pose"},
    writes={"error": "pose"},
    latex=r"{}^{E}T_{d,c} = \min_{k \in \{0..3\}} {}^{E}_{G}T_c\,"
    r"R_z(k\tfrac{\pi}{2})\left({}^{E}_{G}T_d\right)^{-1}",
)
def pose_error_mod90(X_current: pin.SE3, X_desired: pin.SE3) -> dict[str, pin.SE3]:
    """The seed's error, for a cube: of its four grasps (yaw modulo 90°), the nearest."""
    best, best_angle = None, math.inf
    for k in range(4):
        turn = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, k * math.pi / 2), np.zeros(3))
        error = X_current * turn * X_desired.inverse()
        angle = float(np.linalg.norm(pin.log3(error.rotation)))
        if angle < best_angle:
            best, best_angle = error, angle
    assert best is not None
    return {"error": best}


@transition_block(
    reads={"error": "pose", "X_0E": "pose"},
    writes={"target": "pose", "aligned": "bool"},
    params=("hover_m", "slope", "yaw_slope_m_per_rad"),
    latex=r"{}^{E}T_{a} = \mathrm{approach}\left({}^{E}T_{d,c}\right)",
)
def approach_from_above(
    error: pin.SE3,
    X_0E: pin.SE3,
    hover_m: float = 0.10,
    slope: float = 2.0,
    yaw_slope_m_per_rad: float = 0.2,
) -> dict[str, object]:
    """The grasp pose, raised while the gripper is not yet over the cube.

    The gripper may be at most `slope` × (horizontal distance) + `yaw_slope` × (yaw error)
    below `hover_m` above the grasp height; so it first aligns above the cube, then comes
    down. `aligned` tells that the target is the grasp pose itself.
    """
    X_0D = X_0E * error  # the desired gripper pose in frame 0
    d_xy = float(np.linalg.norm((X_0D.translation - X_0E.translation)[:2]))
    yaw_err = abs(float(pin.log3(error.rotation)[2])) if error.rotation is not None else 0.0
    raise_m = min(hover_m, slope * d_xy + yaw_slope_m_per_rad * yaw_err)
    if raise_m <= 1e-4:
        return {"target": error, "aligned": True}
    X_0A = pin.SE3(X_0D.rotation, X_0D.translation + raise_m * _Z)
    return {"target": X_0E.actInv(X_0A), "aligned": False}


@transition_block(
    reads={
        "target": "pose",
        "aligned": "bool",
        "error": "pose",
        "X_0E": "pose",
        "t": "float",
        "t_p": "float",
        "n": "int",
        "closing": "bool",
    },
    writes={"held": "pose", "held_aligned": "bool"},
    params=("unseen_s", "n_min", "n_trusted", "hover_m", "clear_z", "near_m"),
    latex=r"{}^{E}T_{h} = \mathrm{clear}\left({}^{E}T_{a},\ {}^{E}T_{d,c},\ t - \hat t_G\right)",
)
def keep_clear_of_neighbours(
    target: pin.SE3,
    aligned: bool,
    error: pin.SE3,
    X_0E: pin.SE3,
    t: float,
    t_p: float,
    n: int,
    closing: bool,
    unseen_s: float = 0.4,
    n_min: int = 0,
    n_trusted: int = 2**31 - 1,
    hover_m: float = 0.10,
    clear_z: float = 0.20,
    near_m: float = 0.05,
) -> dict[str, object]:
    """The approach's target, kept from sweeping the fingers through the cubes around
    the one picked. Until the fingers close:

    - when the cube has not been seen for `unseen_s` (and its track holds at least `n_min`
      measurements: a younger one is `settle_first`'s, which sends the gripper away), the
      target is `hover_m` above the predicted grasp pose, not the grasp pose itself. Near
      the grasp the gripper hides the cube and the track coasts on the belt's speed, and a
      grasp closes about 0.2 s after the last sight; a track that coasts longer is of a
      cube the fingers met, or one the camera no longer finds, and followed at the grasp
      height it swept the open fingers along the belt. Held above it, the gripper waits
      for the cube to be seen again, or for the Pick to give it up (`pick_status`). A
      track of `n_trusted` measurements or more is followed down even so: its cube rode
      the belt in view for a while at the speed the track knows, and was lost to sight
      because the arm came between it and the camera, or because it rode out of the
      camera's view before the gripper was there; held above it, the gripper let it pass;
    - when the gripper is below `clear_z` (frame 0; the top of a 60 mm cube on the belt
      is at 0.16 m) and the target lies more than `near_m` away horizontally, the target is
      straight above the gripper: it rises clear of the cubes before it crosses them. The
      track starts again on another cube when its own is hidden for a while, and the
      target then jumps 0.1 m or more along the belt; the approach's cone raises the
      target, but the gripper went there in a straight line, low, through the cubes.

    `held_aligned` is `aligned` when the target is the approach's, else false.
    """
    if closing:
        return {"held": target, "held_aligned": bool(aligned)}
    if (t - t_p) > unseen_s and n_min <= n < n_trusted:
        X_0D = X_0E * error  # the grasp pose in frame 0
        X_0A = pin.SE3(X_0D.rotation, X_0D.translation + hover_m * _Z)
        aligned = False
    else:
        X_0A = X_0E * target
    via = _straight_up(X_0E, X_0A, clear_z, near_m)  # as lift_first does
    if via is not None:
        return {"held": via, "held_aligned": False}
    return {"held": X_0E.actInv(X_0A), "held_aligned": bool(aligned)}


@transition_block(
    reads={"error": "pose", "X_0E": "pose"},
    writes={"target": "pose", "direct": "bool"},
    params=("safe_z", "near_m"),
    latex=r"{}^{E}T_{a} = \mathrm{lift}\left({}^{E}T_{d,c}\right)",
)
def lift_first(
    error: pin.SE3, X_0E: pin.SE3, safe_z: float = 0.30, near_m: float = 0.05
) -> dict[str, object]:
    """Go up to `safe_z` before travelling sideways (carrying a cube off the belt).

    While more than `near_m` from the target horizontally and below `safe_z`, the target
    is straight above the current position (`direct` false: a via point).
    """
    via = _straight_up(X_0E, X_0E * error, safe_z, near_m)
    if via is not None:
        return {"target": via, "direct": False}
    return {"target": error, "direct": True}


def _straight_up(X_0E: pin.SE3, X_0D: pin.SE3, safe_z: float, near_m: float) -> pin.SE3 | None:
    """The via point straight above the gripper (in its frame E) while it is below `safe_z`
    and more than `near_m` from `X_0D` horizontally; None once it may go there directly."""
    p = X_0E.translation
    d_xy = float(np.linalg.norm((X_0D.translation - p)[:2]))
    if d_xy > near_m and p[2] < safe_z - 0.01:
        up = np.array([p[0], p[1], max(safe_z, float(X_0D.translation[2]))])
        return X_0E.actInv(pin.SE3(X_0E.rotation, up))
    return None


@transition_block(
    reads={"error": "pose", "v": "vector[3]", "X_0E": "pose", "aligned": "bool"},
    writes={"motion": "pose", "arrived": "bool"},
    params=(
        "period_s",
        "max_step_m",
        "max_step_rad",
        "tolerance_m",
        "tolerance_rad",
        "gain",
        "brake_mps2",
    ),
    latex=r"{}^{E}T_{d',c} = R\left({}^{E}T_{a}\right)\,\exp\left(\hat v\,\Delta t\right)",
)
def tracking_regulator(
    error: pin.SE3,
    v: np.ndarray,
    X_0E: pin.SE3,
    aligned: bool,
    period_s: float = 0.01,
    max_step_m: float = 0.01,
    max_step_rad: float = 0.03,
    tolerance_m: float = 0.002,
    tolerance_rad: float = 0.035,
    gain: float = 0.6,
    brake_mps2: float = math.inf,
) -> dict[str, object]:
    """The regulator R for a moving target: feedback on the error plus the belt's motion.

    The feedback takes `gain` of the error per step, limited with the feed-forward to
    `max_step_m` (1 cm in 10 ms: the tip's 1 m/s) and `max_step_rad`. With a moving target
    the motion is never zero, so `arrived` (the error within tolerance at the grasp pose
    itself) stands for the seed's "the motion is zero". With `brake_mps2` the feedback is
    also at most the speed from which the tip stops at the target braking at that rate
    (sqrt(2 a d) per second): the arm lags its command, and an arm coming down on its cube
    at the full step overshot the grasp height — a Panda by 2 cm, onto the belt, bouncing
    up and down over the cube until the Pick was given up.
    """
    p = error.translation * gain
    if math.isfinite(brake_mps2):  # the feedback no faster than stops at the target
        to_go = float(np.linalg.norm(error.translation))
        most = stopping_step(brake_mps2, to_go, period_s)
        size = float(np.linalg.norm(p))
        if size > most:
            p *= most / size
    rot = pin.log3(error.rotation) * gain
    ff = X_0E.rotation.T @ (np.asarray(v, dtype=float) * period_s)
    step = p + ff
    dist, angle = float(np.linalg.norm(step)), float(np.linalg.norm(rot))
    if dist > max_step_m:
        step *= max_step_m / dist
    if angle > max_step_rad:
        rot *= max_step_rad / angle
    arrived = bool(
        aligned
        and np.linalg.norm(error.translation) <= tolerance_m
        and np.linalg.norm(pin.log3(error.rotation)) <= tolerance_rad
    )
    return {"motion": pin.SE3(pin.exp3(rot), step), "arrived": arrived}


def turn_within_base_range(phi: float, turn: float, azimuths: tuple[float, float]) -> float:
    """The turn from azimuth `phi` by `turn`, or the other way round when that way leaves
    `azimuths` (an interval of less than a full turn, unwrapped: the TCP azimuths the base
    joint reaches) and the other stays in it."""
    lo, hi = azimuths
    if hi - lo >= 2 * math.pi:
        return turn
    start = lo + (phi - lo) % (2 * math.pi)  # phi's representative at or above lo
    if start > hi:
        return turn  # the gripper is where the range says it cannot be: leave it
    if lo <= start + turn <= hi:
        return turn
    other = turn - math.copysign(2 * math.pi, turn)
    return other if lo <= start + other <= hi else turn


def _base_azimuths(robot: Mapping[str, Any]) -> tuple[float, float]:
    from redcube.agents.a1.kinematics import arm_model

    arm = arm_model(robot)
    home = np.asarray(robot["home"], dtype=float)
    tcp = arm.fk(home).translation
    offset = math.atan2(tcp[1], tcp[0]) - float(home[0])
    return float(arm.lower[0]) + offset, float(arm.upper[0]) + offset


@transition_block(
    reads={"target": "pose", "X_0E": "pose", "direct": "bool"},
    writes={"routed": "pose", "direct_next": "bool"},
    params=("max_turn_rad", "r_min", "z_min", "robot"),
    latex=r"{}^{E}T_{r} = \mathrm{around}\left({}^{E}T_{a}\right)",
)
def around_the_base(
    target: pin.SE3,
    X_0E: pin.SE3,
    direct: bool,
    max_turn_rad: float = 0.35,
    r_min: float = 0.30,
    z_min: float = 0.25,
    robot: Mapping[str, Any] | None = None,
) -> dict[str, object]:
    """Long moves go round the arm's base on an arc instead of cutting across it.

    A straight line between two far sides of the base passes near its axis, where the arm is
    singular and inverse kinematics throws the shoulder about. When the target's azimuth
    about the base differs from the gripper's by more than `max_turn_rad`, the target
    becomes a point that far round, at a radius of at least `r_min` and a height of at least
    `z_min`; the orientation is the target's.

    The way round never crosses the azimuth ±π (frame 0's -x, behind the arm, away from
    the belt and the container): azimuths are taken in (-π, π] and not wrapped, so a turn
    of more than half a circle goes the long way. Released over the container's spots
    farthest round (azimuth -46°), the gripper's way to a cube at the upstream end of the
    view (137°) was shorter the other way round; the arm went behind itself, stuck there
    for 2 s, and the cube rode past.

    It goes the other way round if the arm's base joint cannot turn that way: with the
    robot description (`robot`), the azimuths the base joint reaches (its limits, the TCP's
    azimuth at `home` less the joint's angle there) decide when they span less than a full
    turn (`turn_within_base_range`).
    """
    X_0D = X_0E * target
    p, d = X_0E.translation, X_0D.translation
    phi_p, phi_d = math.atan2(p[1], p[0]), math.atan2(d[1], d[0])
    turn = phi_d - phi_p
    if robot is not None:
        turn = turn_within_base_range(phi_p, turn, _base_azimuths(robot))
    if abs(turn) <= max_turn_rad:
        return {"routed": target, "direct_next": direct}
    r_p, r_d = math.hypot(p[0], p[1]), math.hypot(d[0], d[1])
    frac = max_turn_rad / abs(turn)
    phi = phi_p + math.copysign(max_turn_rad, turn)
    radius = max(r_min, r_p + (r_d - r_p) * frac)
    z = max(z_min, p[2], d[2])
    waypoint = pin.SE3(X_0D.rotation, np.array([radius * math.cos(phi), radius * math.sin(phi), z]))
    return {"routed": X_0E.actInv(waypoint), "direct_next": False}


@transition_block(
    reads={"X_0E": "pose", "X_0W": "pose"},
    writes={"error": "pose"},
    params=("view_min", "view_max"),
    latex=r"{}^{E}T_{d,c} = \begin{cases} \left({}^{0}_{E}T_c\right)^{-1}\,{}^{0}T_{W} & "
    r"\text{over the camera's view} \\ \mathbf{1} & \text{otherwise}\end{cases}",
)
def clear_the_view(
    X_0E: pin.SE3,
    X_0W: pin.SE3,
    view_min: tuple[float, float] = (-0.45, 0.15),
    view_max: tuple[float, float] = (-0.03, 0.65),
) -> dict[str, pin.SE3]:
    """Idle's target: the waiting pose `X_0W` while the gripper is over the part of the
    belt the camera sees (frame 0's x and y between `view_min` and `view_max`), where it
    would hide the cubes it waits for; else where it is. The waiting pose lies in that box,
    just downstream of the camera's view, so the gripper goes all the way there and stays.

    Idle starts there (the arm's home) and after a Place over the container (outside the
    box, so it holds still); after a Pick given up over the belt, or a cube that slipped out
    while lifted, the gripper would otherwise hover where it was, over the cube."""
    x, y = float(X_0E.translation[0]), float(X_0E.translation[1])
    if view_min[0] <= x <= view_max[0] and view_min[1] <= y <= view_max[1]:
        return {"error": X_0E.actInv(X_0W)}
    return {"error": pin.SE3.Identity()}


@transition_block(
    reads={
        "target": "pose",
        "aligned": "bool",
        "v": "vector[3]",
        "n": "int",
        "X_0E": "pose",
        "X_0W": "pose",
    },
    writes={"settled": "pose", "settled_aligned": "bool", "settled_v": "vector[3]"},
    params=("settle_n", "view_min", "view_max"),
    latex=r"{}^{E}T_{s} = \begin{cases} {}^{E}T_{r} & \hat n \ge n_s \\ "
    r"\mathrm{clear}\left({}^{0}_{E}T_c\right) & \text{otherwise}\end{cases}",
)
def settle_first(
    target: pin.SE3,
    aligned: bool,
    v: np.ndarray,
    n: int,
    X_0E: pin.SE3,
    X_0W: pin.SE3,
    settle_n: int = 4,
    view_min: tuple[float, float] = (-0.45, 0.15),
    view_max: tuple[float, float] = (-0.03, 0.65),
) -> dict[str, object]:
    """Pick goes for the cube only once its track holds `settle_n` measurements; until then
    it does what Idle does (`clear_the_view`: the waiting pose while over the camera's view,
    else hold still), without the belt's feed-forward.

    A cube that slipped out of the lifted gripper is seen again while it falls back past
    the gripper, before it lies on the belt: a track begun then has a speed and a width the
    cube never has on the belt, and a gripper sent back for it struck the falling cube (it
    flew off the belt) or hid it from the camera and closed where it was not. Measurements
    of a falling cube disagree with each other, so its track keeps starting again and does
    not reach `settle_n` until the cube rides the belt."""
    if n >= settle_n:
        return {"settled": target, "settled_aligned": bool(aligned), "settled_v": np.asarray(v)}
    clear = clear_the_view(X_0E=X_0E, X_0W=X_0W, view_min=view_min, view_max=view_max)
    return {"settled": clear["error"], "settled_aligned": False, "settled_v": np.zeros(3)}
