"""Extensions of c1 for the gripper: close on the cube and know when it is held, or lost.

The seed closes the gripper and declares the cube taken (BUSY) in the same step, and opens
it and declares it dropped (FREE) in the same step. Real fingers take a quarter of a
second to close, so here a grasp latches (`closing`) and BUSY waits until the measured
opening stalls on the cube; a release latches (`releasing`) and FREE waits until the
fingers are open. The measured opening also tells a grasp that closed on nothing and a
cube that slipped out while carried: the ways out of Pick and Place the seed lacks. Place's
way to the container (`carry_over`), the spot each cube is released over (`release_spot`)
and the release itself wait for nothing the seed says either: they are here with it.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from redcube.blocks import transition_block


@transition_block(
    reads={"X_0E": "pose", "u_prev": "pose"},
    writes={"X_0E_hat": "pose"},
    latex=r"{}^{0}_{E}\hat T_c = {}^{0}_{E}T_c\,{}^{E}T_{d',c}^{\,prev}",
)
def predict_gripper(X_0E: pin.SE3, u_prev: pin.SE3) -> dict[str, pin.SE3]:
    """Where the gripper is now: the reported pose is a control step old and the previous
    command is still being made (a Smith predictor for the effector's one-step delay)."""
    return {"X_0E_hat": X_0E * u_prev}


@transition_block(
    reads={"arrived": "bool", "closing": "bool", "w": "float", "k": "float", "w_max": "float"},
    writes={"w_e": "float", "closing_next": "bool"},
    latex=r"w_e = \begin{cases} w - k & \text{arrived, or closing} \\ "
    r"w_{max} & \text{otherwise}\end{cases}",
)
def grip(arrived: bool, closing: bool, w: float, k: float, w_max: float) -> dict[str, object]:
    """Pick's gripper: close on the cube (its width less the margin) from arrival on."""
    closing_next = bool(closing or arrived)
    return {"w_e": float(w - k) if closing_next else float(w_max), "closing_next": closing_next}


@transition_block(
    reads={
        "closing": "bool",
        "w_c": "float",
        "w_c_prev": "float",
        "w": "float",
        "k": "float",
        "t": "float",
        "t_p": "float",
        "X_0G": "pose",
        "n": "int",
    },
    writes={"STATUS": "enum", "give_up": "bool", "closing_after": "bool", "n_after": "int"},
    params=("stall_m", "empty_m", "lost_after_s", "x_max", "stuck_after_s"),
    latex=r"STATUS = \begin{cases} BUSY & \text{closing} \wedge w_c \text{ stalled above } w - k \\"
    r" FREE & \text{otherwise}\end{cases}",
)
def pick_status(
    closing: bool,
    w_c: float,
    w_c_prev: float,
    w: float,
    k: float,
    t: float,
    t_p: float,
    X_0G: pin.SE3,
    n: int,
    stall_m: float = 0.0003,
    empty_m: float = 0.002,
    lost_after_s: float = 1.0,
    x_max: float = 0.40,
    stuck_after_s: float = math.inf,
) -> dict[str, object]:
    """BUSY once the closing fingers stall on the cube; give up when they close on nothing,
    when the cube has not been seen for `lost_after_s`, or when it passes `x_max` (frame 0)
    before the grasp, beyond which the arm cannot follow it; and, once closing, when the
    grasp has neither held nor closed on nothing `stuck_after_s` after the cube was last
    seen (the fingers stalled on something wider than the cube: a corner of a cube that is
    not where the track says, pinned against the belt). Giving up forgets the track and
    the closing latch, so the next Pick starts afresh."""
    if closing:
        if w_c < w - k + empty_m:
            status, give_up = "FREE", True
        elif abs(w_c - w_c_prev) <= stall_m and w_c <= w + empty_m:
            status, give_up = "BUSY", False
        else:
            status, give_up = "FREE", (t - t_p) > stuck_after_s
    else:
        status = "FREE"
        give_up = (t - t_p) > lost_after_s or float(X_0G.translation[0]) > x_max
    return {
        "STATUS": status,
        "give_up": bool(give_up),
        "closing_after": bool(closing and not give_up),
        "n_after": 0 if give_up else int(n),
    }


@transition_block(
    reads={"error": "pose", "X_0E": "pose"},
    writes={"target": "pose", "direct": "bool"},
    params=("safe_z", "low_z", "slope", "over_m"),
    latex=r"{}^{E}T_{a} = \mathrm{carry}\left({}^{E}T_{d,c}\right)",
)
def carry_over(
    error: pin.SE3,
    X_0E: pin.SE3,
    safe_z: float = 0.30,
    low_z: float = 0.27,
    slope: float = 1.0,
    over_m: float = 0.0,
) -> dict[str, object]:
    """Place's way to the release pose (`error`), a continuous function of where the gripper
    is, so that its target never jumps from one step to the next.

    The way's height at the gripper's horizontal distance s from the release pose is
    `safe_z` far off and comes down over the release pose in a funnel, `slope` × s above it
    (so the gripper travels at `safe_z` and descends only over the container). The target
    is the way's height above a point a share f of the way from the gripper to the release
    pose horizontally: f is 0 (straight up) while the gripper is below `low_z` (or 3 cm
    below the way's height, over the release pose), rises with its height, and is 1 from
    1 cm below the way's height on. So a cube is lifted off the belt before it travels
    sideways, as `lift_first` lifts it — a cube that slips out while it is raised falls
    back onto the belt, where it is picked again; one that slipped once the arm had begun
    to move sideways was thrown off the belt — but a gripper that sags below `safe_z` on
    its way over, or overshoots its descent, is not sent straight up again: `lift_first`'s
    via point, taken below `safe_z` less 1 cm, and its straight line to the release pose
    above it, made the gripper bob over the container. Over the release pose — within
    `over_m` / 2 of it horizontally, f rising to 1 from `over_m` in — f is 1 however low the
    gripper is: one that overshot its descent under the release pose is not sent straight
    up, a few centimetres beside it, to come down and overshoot again (an arm caught so
    rose and fell between 0.21 and 0.31 m, 2 cm beside the release pose, for 35 s, and
    never let go). `direct`: f is 1.
    """
    X_0D = X_0E * error  # the release pose in frame 0
    p, d = X_0E.translation, X_0D.translation
    s = float(np.linalg.norm((d - p)[:2]))
    way_z = float(d[2]) + min(max(safe_z - float(d[2]), 0.0), slope * s)
    low = min(low_z, way_z - 0.03)
    f = min(max((float(p[2]) - low) / (way_z - 0.01 - low), 0.0), 1.0)
    if over_m > 0.0:
        f = max(f, min(max((over_m - s) / (over_m / 2), 0.0), 1.0))
    xy = p[:2] + f * (d[:2] - p[:2])
    X_0A = pin.SE3(X_0D.rotation, np.array([xy[0], xy[1], way_z]))
    return {"target": X_0E.actInv(X_0A), "direct": bool(f >= 1.0)}


@transition_block(
    reads={"X_0P": "pose", "n": "int"},
    writes={"X_0P_n": "pose"},
    params=("spots",),
    latex=r"{}^{0}T_{P,n} = {}^{0}T_{P}\,\mathrm{Tr}\left(s_{n \bmod N}\right)",
)
def release_spot(
    X_0P: pin.SE3, n: int, spots: tuple[tuple[float, float], ...] = ((0.0, 0.0),)
) -> dict[str, pin.SE3]:
    """The container's pose moved to the spot (x, y in the container's frame) where the
    n-th cube is to be released: the spots in turn, then again from the first. Released
    over one point, the cubes stood on each other: a tower rises above the walls, and a
    cube at rest there is not in the container (c1 does not see into it)."""
    x, y = spots[int(n) % len(spots)]
    return {"X_0P_n": X_0P * pin.SE3(np.eye(3), np.array([float(x), float(y), 0.0]))}


@transition_block(
    reads={
        "X_0E": "pose",
        "X_0E_prev": "pose",
        "X_0P": "pose",
        "X_EP_d": "pose",
        "releasing": "bool",
        "w_p": "float",
        "w_max": "float",
    },
    writes={"w_e": "float", "releasing_next": "bool"},
    params=("tolerance_m", "tolerance_rad", "still_mps", "period_s"),
    latex=r"w_e = \begin{cases} w_{max} & \text{still at the release pose, or releasing} \\ "
    r"w_p & \text{otherwise}\end{cases}",
)
def release(
    X_0E: pin.SE3,
    X_0E_prev: pin.SE3,
    X_0P: pin.SE3,
    X_EP_d: pin.SE3,
    releasing: bool,
    w_p: float,
    w_max: float,
    tolerance_m: float = 0.005,
    tolerance_rad: float = 0.05,
    still_mps: float = 0.05,
    period_s: float = 0.01,
) -> dict[str, object]:
    """Place's gripper: keep the grip until the gripper is still at the release pose, then
    open (latched).

    `X_0E` and `X_0E_prev` are the gripper's reported poses now and one control step ago:
    the arm, not the command. The gripper is at the release pose (`X_0P` × `X_EP_d`⁻¹, the
    pose itself, not a point on the way) when within `tolerance_m` and `tolerance_rad` of
    it, and still when it moved less than `still_mps` × `period_s` in the step. A release
    judged on the predicted pose opened the fingers as the gripper swung through the
    release pose at 1.3 m/s (the arm lagging its command), and threw the cube."""
    X_0R = X_0P * X_EP_d.inverse()
    offset = X_0R.actInv(X_0E)
    there = bool(
        float(np.linalg.norm(offset.translation)) <= tolerance_m
        and float(np.linalg.norm(pin.log3(offset.rotation))) <= tolerance_rad
    )
    moved = float(np.linalg.norm(X_0E.translation - X_0E_prev.translation))
    still = moved <= still_mps * period_s
    releasing_next = bool(releasing or (there and still))
    return {"w_e": float(w_max) if releasing_next else float(w_p), "releasing_next": releasing_next}


@transition_block(
    reads={"releasing": "bool", "w_c": "float", "w_p": "float", "w_max": "float", "n": "int"},
    writes={"STATUS": "enum", "slipped": "bool", "n_next": "int"},
    params=("open_m", "empty_m"),
    latex=r"STATUS = \begin{cases} FREE & \text{released and open, or slipped} \\ "
    r"BUSY & \text{otherwise}\end{cases}",
)
def place_status(
    releasing: bool,
    w_c: float,
    w_p: float,
    w_max: float,
    n: int = 0,
    open_m: float = 0.004,
    empty_m: float = 0.002,
) -> dict[str, object]:
    """FREE once the fingers are open over the container, or when the cube slipped out while
    carried (the fingers closed to the command with nothing between them). `n_next` counts
    the cubes released (`n`, one more once the fingers are open: the next cube goes to the
    next spot, and this one's spot holds while the fingers open)."""
    if releasing:
        opened = bool(w_c >= w_max - open_m)
        return {
            "STATUS": "FREE" if opened else "BUSY",
            "slipped": False,
            "n_next": int(n) + 1 if opened else int(n),
        }
    slipped = bool(w_c < w_p + empty_m)
    return {"STATUS": "FREE" if slipped else "BUSY", "slipped": slipped, "n_next": int(n)}


@transition_block(reads={"motion": "pose"}, writes={"u": "pose"})
def remember(motion: pin.SE3) -> dict[str, pin.SE3]:
    """The command just sent, kept for the next step's gripper prediction."""
    return {"u": pin.SE3(motion)}
