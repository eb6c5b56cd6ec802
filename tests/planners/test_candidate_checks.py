"""The candidate's own-constraint check on hand-built trajectories that break one constraint at one step
(the planner only ever hands it feasible candidates, so these paths are not exercised otherwise)."""
import numpy as np

from planners.contract import VehicleLimits
from planners.dmpc.candidate import candidate_from, check_pair, check_vehicle
from planners.dmpc.problem import Traj, make_vehicle_model
from planners.model.linear_model import double_integrator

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


def test_the_candidate_absorbs_any_state_error_in_two_steps():
    """Deadbeat (L_K^2 = 0): from the third state on the shifted candidate is back on the previous plan,
    and its inputs from the third on are the previous plan's own."""
    A, B = double_integrator(VM.T_s)
    prev_us = np.array([[0.1, -0.2], [0.3, 0.0], [-0.1, 0.1], [0.0, 0.2], [0.2, 0.2]])
    prev_xs = [np.array([0.0, 0.0, 5.0, 1.0])]
    for u in prev_us:
        prev_xs.append(A @ prev_xs[-1] + B @ u)
    prev_xs = np.array(prev_xs)
    e = np.array([0.7, -0.4, 0.3, 0.25])  # any error: position and velocity
    tr = candidate_from(VM, prev_xs, prev_us, 1, prev_xs[1] + e)
    assert tr.us.shape == (4, 2) and np.allclose(tr.xs[0], prev_xs[1] + e)
    assert np.abs(tr.xs[1] - prev_xs[2]).max() > 0.1  # one step is not enough
    assert np.allclose(tr.xs[2:], prev_xs[3:], atol=1e-9)
    assert np.allclose(tr.us[2:], prev_us[3:], atol=1e-12)
    assert candidate_from(VM, prev_xs, prev_us, 5, prev_xs[5]) is None  # no steps left


# The tightened bounds from step 2 on, worked by hand for T = 1 s, F_w = 0.01 m/s^2 (deadbeat K B = -2,
# K L_K B = 1; S B = T, S L_K B = -T; box images' 2-norms): force d = 3 sqrt(2) F_w, speed c = 2 sqrt(2) T F_w.
D2, C2, TOL = 3 * 2**0.5 * 0.01, 2 * 2**0.5 * 0.01, 1e-3


def test_the_check_tolerance_is_a_slack_not_a_tightening():
    face = VM.G[0]  # a unit face normal of the polygons: the component along it is what the face bounds
    for f, ok in ((1.0 - D2 + TOL / 2, True), (1.0 - D2 + 2 * TOL, False)):
        us = np.zeros((3, 2))
        us[2] = f * face
        assert (check_vehicle(VM, _traj(us), GOAL, 1.0, TOL) == []) is ok, f
    for v, ok in ((10.0 - C2 + TOL / 2, True), (10.0 - C2 + 2 * TOL, False)):
        speeds = np.zeros((4, 2))
        speeds[2] = v * face
        assert (check_vehicle(VM, _traj(np.zeros((3, 2)), speeds), GOAL, 1.0, TOL) == []) is ok, v
    for r, ok in ((1.0 - 0.01 + TOL / 2, True), (1.0 - 0.01 + 2 * TOL, False)):  # a(3) = T^2 F_w
        tr = _traj(np.zeros((3, 2)))
        tr.xs[3, :2] = [r, 0.0]
        assert (check_vehicle(VM, tr, GOAL, 1.0, TOL) == []) is ok, r


def _pair_traj(points):
    """A trajectory through positions (n+1, 2) (m), inputs zero: only positions matter to the pair check."""
    xs = np.zeros((len(points), 4))
    xs[:, :2] = points
    return Traj(xs=xs, us=np.zeros((len(points) - 1, 2)))


def test_the_pair_check_needs_the_same_face_at_both_ends_of_every_step():
    rq = np.zeros((4, 2))  # the other aircraft holds the origin
    Lb = np.full(4, 5.0)
    # east of it by 10 m, by 6 m twice (2 m north), then north of it by 8 m at x = 0: the last step
    # changes face (east 6 then 0; north 2 then 8), cutting the box's corner though both ends are clear
    tr = _pair_traj([[10.0, 0.0], [6.0, 0.0], [6.0, 2.0], [0.0, 8.0]])
    out = check_pair(tr, rq, 10, Lb, 1e-6)
    assert len(out) == 1 and out[0].startswith("separation on step 2->3:")
    # west, then south: both faces negative, each step on one face
    assert check_pair(_pair_traj([[-9.0, 0.0], [-9.0, -9.0], [0.0, -9.0], [0.0, -6.0]]), rq, 10, Lb, 1e-6) == []
    # the second end of a step inside the box is a violation of that step only
    out = check_pair(_pair_traj([[10.0, 0.0], [4.0, 0.0], [10.0, 0.0], [10.0, 0.0]]), rq, 10, Lb, 1e-6)
    assert [o.split(":")[0] for o in out] == ["separation on step 0->1", "separation on step 1->2"]
    # only the steps while the other's plan lasts (T_q = 1) are checked
    assert check_pair(_pair_traj([[10.0, 0.0], [10.0, 0.0], [0.0, 0.0], [0.0, 0.0]]), rq, 1, Lb, 1e-6) == []
    assert len(check_pair(_pair_traj([[10.0, 0.0], [10.0, 0.0], [0.0, 0.0], [0.0, 0.0]]), rq, 2, Lb, 1e-6)) == 1
    # the bound per sample: 5 m at the start of the step, 12 m at its end
    assert len(check_pair(_pair_traj([[10.0, 0.0], [10.0, 0.0]]), rq[:2], 10, np.array([5.0, 12.0]), 1e-6)) == 1


def test_the_minimum_speed_is_checked_at_its_tightened_bound():
    vm = make_vehicle_model("a", VehicleLimits(v_max_mps=10.0, f_max_mps2=1.0, f_w_mps2=0.01, v_min_mps=5.0), 1.0, 5)
    face = vm.G_in[0]
    for v, ok in ((5.0 + C2 - TOL / 2, True), (5.0 + C2 - 2 * TOL, False)):  # v_min + c(2)
        speeds = np.tile(8.0 * face, (4, 1))
        speeds[2] = v * face
        out = check_vehicle(vm, _traj(np.zeros((3, 2)), speeds), GOAL, 1.0, TOL)
        assert (out == []) is ok, (v, out)
        if not ok:
            assert len(out) == 1 and out[0].startswith("min speed at step 2:")
