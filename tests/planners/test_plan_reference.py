"""Plan references, the per-tick path of the run loop: exact ZOH motion between samples, the first sample
before the time base, constant velocity past the end; ``reference_xy`` and ``accel_xy`` agree with
``reference`` to the last bit."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.contract import Plan


def _zoh_plan(acc: np.ndarray, t0: float, dt: float, p0=(100.0, -50.0), v0=(40.0, 20.0)) -> Plan:
    pos, vel = [np.array(p0, float)], [np.array(v0, float)]
    for a in acc:
        pos.append(pos[-1] + vel[-1] * dt + 0.5 * a * dt * dt)
        vel.append(vel[-1] + a * dt)
    return Plan("a1", t0, dt, np.array(pos), np.array(vel), np.asarray(acc, float))


@settings(max_examples=60, deadline=None)
@given(acc=st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=1, max_size=12),
       t0=st.floats(0, 100), dt=st.sampled_from([1.0, 2.5, 5.0]), u=st.floats(-0.3, 1.3))
def test_reference_forms_agree_and_follow_the_zoh_motion(acc, t0, dt, u):
    plan = _zoh_plan(np.array(acc), t0, dt)
    t = t0 + u * plan.n_steps * dt
    px, py, vx, vy, ax, ay = plan.reference_xy(t)
    p, v, a = plan.reference(t)
    assert (px, py, vx, vy, ax, ay) == (*p.tolist(), *v.tolist(), *a.tolist())
    assert plan.accel_xy(t) == (ax, ay)
    # one sampler kept across many ticks (as the run loop keeps one per plan) gives every sample exactly
    sp = plan.sampler()
    for tt in (t0 - 1.0, t, t0 + 0.5 * dt, t, t0 + (plan.n_steps + 2) * dt, t):
        p, v, a = plan.reference(tt)
        assert sp.reference_xy(tt) == (*p.tolist(), *v.tolist(), *a.tolist())
        assert sp.accel_xy(tt + 0.3) == tuple(plan.reference(tt + 0.3)[2].tolist())
    tau = t - t0
    if tau <= 0:
        assert (px, py, vx, vy, ax, ay) == (*plan.positions_m[0], *plan.velocities_mps[0], 0.0, 0.0)
    elif tau >= plan.n_steps * dt:
        d = tau - plan.n_steps * dt
        assert np.allclose((px, py), plan.positions_m[-1] + plan.velocities_mps[-1] * d)
        assert (ax, ay) == (0.0, 0.0)
    else:
        j = int(tau // dt)
        h = tau - j * dt
        want = plan.positions_m[j] + plan.velocities_mps[j] * h + 0.5 * plan.accels_mps2[j] * h * h
        assert np.allclose((px, py), want, rtol=0, atol=1e-9)
        assert (ax, ay) == tuple(plan.accels_mps2[j].tolist())


def test_the_reference_is_continuous_at_the_samples():
    plan = _zoh_plan(np.array([[0.5, -0.2], [-0.3, 0.4], [0.0, 0.1]]), 10.0, 5.0)
    for j in range(1, plan.n_steps + 1):
        before = plan.reference_xy(10.0 + j * 5.0 - 1e-9)
        at = plan.reference_xy(10.0 + j * 5.0)
        assert np.allclose(before[:4], at[:4], atol=1e-6)
        assert np.allclose(at[:2], plan.positions_m[j], rtol=0, atol=1e-9)
