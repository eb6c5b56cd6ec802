"""The candidate's own-constraint check on hand-built trajectories that break one constraint at one step
(the planner only ever hands it feasible candidates, so these paths are not exercised otherwise)."""
import numpy as np

from planners.contract import VehicleLimits
from planners.dmpc.candidate import check_vehicle
from planners.dmpc.problem import Traj, make_vehicle_model

# F = 1 m/s^2, V = 10 m/s, F_w small: the margins are far below the 5 m/s^2 and 20 m/s used here
VM = make_vehicle_model("a", VehicleLimits(v_max_mps=10.0, f_max_mps2=1.0, f_w_mps2=0.01), 1.0, 5)
GOAL = np.zeros(2)


def _traj(us, speeds=None):
    """Held at the goal (positions 0), inputs us (n, 2), speeds per state (n+1, 2) (zero by default)."""
    us = np.array(us, float)
    xs = np.zeros((us.shape[0] + 1, 4))
    if speeds is not None:
        xs[:, 2:] = speeds
    return Traj(xs=xs, us=us)


def test_a_force_beyond_the_bound_only_at_step_0_fails_the_check():
    assert check_vehicle(VM, _traj([[0, 0], [0, 0], [0, 0]]), GOAL, 1.0, 1e-6) == []
    out = check_vehicle(VM, _traj([[5, 0], [0, 0], [0, 0]]), GOAL, 1.0, 1e-6)
    assert len(out) == 1 and out[0].startswith("force at step 0:")
    out = check_vehicle(VM, _traj([[0, 0], [0, 0], [0, -5]]), GOAL, 1.0, 1e-6)  # the last input too
    assert len(out) == 1 and out[0].startswith("force at step 2:")


def test_a_speed_beyond_the_bound_only_at_the_last_state_fails_the_check():
    speeds = np.zeros((4, 2))
    speeds[3] = [0.0, 20.0]
    out = check_vehicle(VM, _traj([[0, 0]] * 3, speeds), GOAL, 1.0, 1e-6)
    assert len(out) == 1 and out[0].startswith("speed at step 3:")


def test_the_terminal_box_is_checked_at_the_arrival_step():
    tr = _traj([[0, 0]] * 3)
    tr.xs[3, :2] = [0.0, 2.0]  # 2 m from the goal against a 1 m box
    out = check_vehicle(VM, tr, GOAL, 1.0, 1e-6)
    assert len(out) == 1 and out[0].startswith("terminal box at step 3:")
    tr.xs[3, :2] = [0.0, 0.5]
    assert check_vehicle(VM, tr, GOAL, 1.0, 1e-6) == []
    # the box is tightened by a(3) = (T^2/2 + T^2/2) F_w = 0.01 m (deadbeat: P B = P L_K B = T^2/2, and
    # L_K^2 = 0): 0.995 m is inside the 1 m box but outside the tightened one
    tr.xs[3, :2] = [0.995, 0.0]
    out = check_vehicle(VM, tr, GOAL, 1.0, 1e-6)
    assert len(out) == 1 and out[0].startswith("terminal box at step 3:")
    tr.xs[3, :2] = [0.985, 0.0]
    assert check_vehicle(VM, tr, GOAL, 1.0, 1e-6) == []
