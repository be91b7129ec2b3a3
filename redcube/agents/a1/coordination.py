"""Blocks of the coordination between two pickers on one belt (specs/two_arms.yaml).

The upstream agent claims the cube it is going for: in every step of its Pick, its c1
sends the downstream agent's c1 its track of that cube — where the cube was in the world
frame W (the plant's frame), when, and the belt's velocity — and the time it sent it
(`claim_in_world`). The downstream agent gives up a Pick of a cube that lies within a
clearance along the belt of the claimed cube carried forward to now, while the claim is
fresh (`yield_to_claim`), and it leaves alone the cubes still upstream of its own part of the
belt: so it never goes for the upstream arm's cube, keeps its arm clear of the upstream
arm (which works, and swings to its container, upstream of that part), and takes every
cube the upstream arm lets pass.

Each agent works in its own frame 0, its arm's base frame; `T_W_0` (a block parameter)
places that frame in the world, so that the two agents speak of one place the same way.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from redcube.agents.a1.receptor import camera_pose
from redcube.blocks import transition_block


def _along(belt_direction: Sequence[float]) -> np.ndarray:
    along = np.asarray(belt_direction, dtype=float)
    return along / np.linalg.norm(along)


@transition_block(
    reads={"p": "vector[3]", "v": "vector[3]", "t_p": "float", "t": "float"},
    writes={"p_W": "vector[3]", "v_W": "vector[3]", "t_W": "float", "t_sent": "float"},
    params=("T_W_0",),
    latex=r"\left(p^{W}_{k}, v^{W}_{k}\right) = \left({}^{W}T_{0}\,\hat p_G,\ "
    r"{}^{W}R_{0}\,\hat v_G\right)",
)
def claim_in_world(
    p: np.ndarray, v: np.ndarray, t_p: float, t: float, T_W_0: Any = "identity"
) -> dict[str, object]:
    """The claim: the tracked cube's position `p` (frame 0, at time `t_p`) and the belt's
    velocity `v`, in the world frame W, with the time `t` it is sent."""
    X_W0: pin.SE3 = camera_pose(T_W_0)
    return {
        "p_W": X_W0.act(np.asarray(p, dtype=float)),
        "v_W": X_W0.rotation @ np.asarray(v, dtype=float),
        "t_W": float(t_p),
        "t_sent": float(t),
    }


@transition_block(
    reads={
        "closing": "bool",
        "X_0G": "pose",
        "t": "float",
        "p_k": "vector[3]",
        "v_k": "vector[3]",
        "t_k": "float",
        "t_sent": "float",
    },
    writes={"yielded": "bool"},
    params=("T_W_0", "belt_direction", "clearance_m", "hold_s", "region_start_m"),
    latex=r"y = \neg c_{cl} \wedge \left(d^{T}p^{W}_G < a \vee \left(t - t_s \le h \wedge "
    r"\left|d^{T}\left(p^{W}_G - p_k - v_k (t_s - t_k)\right)\right| \le c\right)\right)",
)
def yield_to_claim(
    closing: bool,
    X_0G: pin.SE3,
    t: float,
    p_k: np.ndarray,
    v_k: np.ndarray,
    t_k: float,
    t_sent: float,
    T_W_0: Any = "identity",
    belt_direction: Sequence[float] = (1.0, 0.0, 0.0),
    clearance_m: float = 0.40,
    hold_s: float = 2.0,
    region_start_m: float = -1e9,
) -> dict[str, bool]:
    """Whether to yield the cube being picked (`X_0G`, its prediction now in frame 0): not
    when the fingers are already closing on it; yes when it lies upstream of
    `region_start_m` along the belt in W (where the other arm works: it is not yet this
    agent's), or within `clearance_m` along the belt of the other agent's claimed cube
    while the claim is fresh (sent at most `hold_s` ago).

    The claimed cube is carried forward at the belt's velocity up to the time the claim
    was sent, not beyond: once the other agent stops claiming, it has grasped the cube and
    lifts it where it was (or has given it up), so its arm is there for a while."""
    if closing:
        return {"yielded": False}
    along = _along(belt_direction)
    cube = camera_pose(T_W_0).act(np.asarray(X_0G.translation, dtype=float))
    if float(along @ cube) < region_start_m:
        return {"yielded": True}
    if t - t_sent > hold_s:
        return {"yielded": False}
    claimed = np.asarray(p_k, dtype=float) + np.asarray(v_k, dtype=float) * (t_sent - t_k)
    return {"yielded": abs(float(along @ (cube - claimed))) <= clearance_m}


@transition_block(
    reads={"give_up": "bool", "closing": "bool", "n": "int", "yielded": "bool"},
    writes={"give_up_k": "bool", "closing_k": "bool", "n_k": "int"},
    latex=r"g' = g \vee y",
)
def give_up_yielded(give_up: bool, closing: bool, n: int, yielded: bool) -> dict[str, object]:
    """Pick's status with a yielded cube given up: the track forgotten (`n_k` 0) and the
    closing latch off, as Pick's own giving up does."""
    if yielded:
        return {"give_up_k": True, "closing_k": False, "n_k": 0}
    return {"give_up_k": bool(give_up), "closing_k": bool(closing), "n_k": int(n)}
