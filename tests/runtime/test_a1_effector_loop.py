"""a1's virtual effector under the interpreter's rules: Move lasts exactly n_d steps per command."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from redcube.runtime.compiled import SubsystemRunner
from redcube.spec.load import load_spec
from tests.conftest import SPECS

SYSTEM = load_spec(SPECS / "agent_a1.yaml")
E1 = SYSTEM.subsystem("e1_1")
HOME = E1.memory["theta_p"].init
ROBOT = SYSTEM.devices["E1"].params["robot"]


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.integers(1, 12), st.integers(0, 3)), min_size=1, max_size=6))
def test_move_lasts_n_d_steps_and_reports_once_per_command(commands):
    runner = SubsystemRunner(E1, check_contracts=True)
    m_c = HOME * 100.0
    t = 0
    for n_d, idle_gap in commands:
        motion = pin.SE3(pin.rpy.rpyToMatrix(0, 0, 0.01), np.array([0.002, -0.001, 0.001]))
        runner.deliver("x_c", {"T_E_dpc": motion, "n_d": n_d, "w_e": 0.05})
        moves = []
        for _ in range(n_d):
            runner.deliver("x_E", {"m_c": m_c, "w_c": 0.05})
            result = runner.step(t / 1000)
            runner.commit(result)
            t += 1
            moves.append(result)
        assert [r.behaviour for r in moves] == ["Move"] * n_d
        assert [r.steps for r in moves] == list(range(1, n_d + 1))
        assert [r.ended for r in moves] == [False] * (n_d - 1) + [True]
        assert all("y_E" in r.writes for r in moves)
        assert ["y_c" in r.writes for r in moves] == [False] * (n_d - 1) + [True]
        for _ in range(idle_gap):
            runner.deliver("x_E", {"m_c": m_c, "w_c": 0.05})
            result = runner.step(t / 1000)
            runner.commit(result)
            t += 1
            assert result.behaviour == "Idle" and result.steps == 1 and result.ended
            assert not result.writes["y_E"]["m_dp"].any()


def test_move_makes_the_commanded_motion_in_n_d_shares():
    runner = SubsystemRunner(E1, check_contracts=True)
    from redcube.agents.a1.kinematics import arm_model

    arm = arm_model(ROBOT)
    start = arm.fk(HOME)
    # within 80 % of every joint's speed limit in 10 ms (1 cm along x from home turns the
    # shoulder at 2.55 rad/s, which within_speed_limits slows: test_effector_speed_limits.py)
    motion = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.02), np.array([0.005, 0.0, -0.0025]))
    runner.deliver("x_c", {"T_E_dpc": motion, "n_d": 10, "w_e": 0.05})
    total = np.zeros(6)
    for i in range(10):
        runner.deliver("x_E", {"m_c": HOME * 100.0, "w_c": 0.05})
        result = runner.step(i / 1000)
        runner.commit(result)
        total += result.writes["y_E"]["m_dp"]
    reached = arm.fk(HOME + total / 100.0)
    assert np.linalg.norm(pin.log6(reached.actInv(start * motion)).vector) < 1e-5
