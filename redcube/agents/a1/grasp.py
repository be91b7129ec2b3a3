"""Extensions of c1 for the gripper: close on the cube and know when it is held, or lost.

The seed closes the gripper and declares the cube taken (BUSY) in the same step, and opens
it and declares it dropped (FREE) in the same step. Real fingers take a quarter of a
second to close, so here a grasp latches (`closing`) and BUSY waits until the measured
opening stalls on the cube; a release latches (`releasing`) and FREE waits until the
fingers are open. The measured opening also tells a grasp that closed on nothing and a
cube that slipped out while carried: the ways out of Pick and Place the seed lacks.
"""

from __future__ import annotations

import math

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
    reads={
        "arrived": "bool",
        "direct": "bool",
        "releasing": "bool",
        "w_p": "float",
        "w_max": "float",
    },
    writes={"w_e": "float", "releasing_next": "bool"},
    latex=r"w_e = \begin{cases} w_{max} & \text{arrived, or releasing} \\ "
    r"w_p & \text{otherwise}\end{cases}",
)
def release(
    arrived: bool, direct: bool, releasing: bool, w_p: float, w_max: float
) -> dict[str, object]:
    """Place's gripper: keep the grip until at the release pose itself (not a via point),
    then open."""
    releasing_next = bool(releasing or (arrived and direct))
    return {"w_e": float(w_max) if releasing_next else float(w_p), "releasing_next": releasing_next}


@transition_block(
    reads={"releasing": "bool", "w_c": "float", "w_p": "float", "w_max": "float"},
    writes={"STATUS": "enum", "slipped": "bool"},
    params=("open_m", "empty_m"),
    latex=r"STATUS = \begin{cases} FREE & \text{released and open, or slipped} \\ "
    r"BUSY & \text{otherwise}\end{cases}",
)
def place_status(
    releasing: bool,
    w_c: float,
    w_p: float,
    w_max: float,
    open_m: float = 0.004,
    empty_m: float = 0.002,
) -> dict[str, object]:
    """FREE once the fingers are open over the container, or when the cube slipped out while
    carried (the fingers closed to the command with nothing between them)."""
    if releasing:
        return {"STATUS": "FREE" if w_c >= w_max - open_m else "BUSY", "slipped": False}
    slipped = bool(w_c < w_p + empty_m)
    return {"STATUS": "FREE" if slipped else "BUSY", "slipped": slipped}


@transition_block(reads={"motion": "pose"}, writes={"u": "pose"})
def remember(motion: pin.SE3) -> dict[str, pin.SE3]:
    """The command just sent, kept for the next step's gripper prediction."""
    return {"u": pin.SE3(motion)}
