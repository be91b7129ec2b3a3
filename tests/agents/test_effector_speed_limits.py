"""e1_1 commands no joint faster than the arm's own speed limit (its URDF's), so the servos
never fall behind the command (docs/reference-agent.md, "Another arm")."""

from __future__ import annotations

import numpy as np
import pytest

from redcube.agents.a1 import effector
from redcube.agents.a1.kinematics import arm_model
from redcube.spec.load import load_spec
from tests.conftest import SPECS

ROBOTS = {
    name: load_spec(SPECS / spec).devices["E1"].params["robot"]
    for name, spec in (("reference", "agent_a1.yaml"), ("panda", "agent_a1_panda.yaml"))
}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_limits_are_the_urdfs(name: str) -> None:
    robot = ROBOTS[name]
    limits = arm_model(robot).model.velocityLimit
    expected = {"reference": [np.pi] * 6, "panda": [2.175] * 4 + [2.61] * 3}[name]
    np.testing.assert_allclose(limits, expected, rtol=1e-6)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_a_step_too_fast_is_scaled_down_whole_and_a_slow_one_left_alone(name: str) -> None:
    robot = ROBOTS[name]
    limits = arm_model(robot).model.velocityLimit
    home = np.array(robot["home"], dtype=float)
    rng = np.random.default_rng(3)
    for _ in range(50):
        direction = rng.normal(size=len(home))
        fast = home + direction * 0.01  # 10 rad/s over 1 ms somewhere: beyond any limit
        out = effector.within_speed_limits(fast, home, robot, period_s=0.001, speed_share=0.8)
        step = out["theta_l"] - home
        assert np.all(np.abs(step) <= 0.8 * limits * 0.001 + 1e-12)
        assert np.isclose(np.max(np.abs(step) / (0.8 * limits * 0.001)), 1.0)  # as fast as allowed
        ratio = step / (fast - home)  # every joint by one factor: the same direction, shorter
        assert np.ptp(ratio) < 1e-9 and 0.0 < ratio[0] < 1.0
        slow = home + direction / np.max(np.abs(direction)) * 0.5 * limits.min() * 0.001
        kept = effector.within_speed_limits(slow, home, robot, period_s=0.001, speed_share=0.8)
        assert np.array_equal(kept["theta_l"], slow)


def test_a_frozen_robot_parameter_s_model_is_found_by_identity_and_is_its_own() -> None:
    """The interpreter hands blocks frozen parameters (read-only mappings all the way
    down); each one's model is kept by identity, and is the model its description builds."""
    from redcube.runtime.compiled import frozen

    reference, panda = (frozen(ROBOTS[name]) for name in ("reference", "panda"))
    from redcube.agents.a1 import kinematics

    assert arm_model(reference) is arm_model(reference)
    assert kinematics._MODELS._kept[id(reference)] == (reference, arm_model(reference))
    assert arm_model(reference) is arm_model(ROBOTS["reference"])  # the same description
    assert arm_model(panda).nq == 7 and arm_model(reference).nq == 6
    again = frozen(ROBOTS["reference"])  # another parameter, equal: the same model
    assert again is not reference and arm_model(again) is arm_model(reference)


def test_gear_ratios_are_kept_by_identity_for_a_frozen_parameter_and_still_checked() -> None:
    """`ByParameter`: a frozen description's gear ratios made once (read-only, shared), a
    plain mapping's made again each time, and a bad one refused either way."""
    from redcube.runtime.compiled import frozen

    reference = frozen(ROBOTS["reference"])
    kept = effector._gears(reference)
    assert kept is effector._gears(reference) and not kept.flags.writeable
    plain = dict(ROBOTS["reference"])
    assert effector._gears(plain) is not effector._gears(plain)
    assert np.array_equal(effector._gears(plain), kept)
    for bad in ({**plain, "gear_ratios": [100] * 5}, {**plain, "gear_ratios": [100] * 5 + [0]}):
        with pytest.raises(ValueError, match="one non-zero number per joint"):
            effector._gears(frozen(bad))
