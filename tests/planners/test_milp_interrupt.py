"""Ctrl-C during a HiGHS solve is held until the solve returns, never lost: HiGHS calls back into Python
during a solve with a MIP start, and a KeyboardInterrupt raised inside that callback would be dropped in
C++ (tests/outputs/test_run_dirs.py interrupts a whole run)."""
from __future__ import annotations

import os
import signal
import time

import pytest

from planners.milp.container import Budget, Milp, _ctrl_c_held


def _sigint_now() -> None:
    os.kill(os.getpid(), signal.SIGINT)
    for _ in range(1000):  # bytecode for the handler to run at
        time.sleep(0)


def test_a_ctrl_c_inside_is_delivered_when_the_solve_returns():
    reached = []
    with pytest.raises(KeyboardInterrupt):
        with _ctrl_c_held():
            _sigint_now()
            reached.append("after the signal")  # held: the code inside runs to its end
    assert reached == ["after the signal"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_previous_handler_decides_what_a_held_ctrl_c_does():
    seen = []
    old = signal.signal(signal.SIGINT, lambda signum, frame: seen.append(signum))
    try:
        with _ctrl_c_held():
            _sigint_now()
            assert seen == []
        for _ in range(1000):
            time.sleep(0)
        assert seen == [signal.SIGINT]
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with _ctrl_c_held():
            _sigint_now()  # ignored before, ignored after
    finally:
        signal.signal(signal.SIGINT, old)


def test_a_solve_with_a_start_returns_its_answer_under_the_hold():
    # min x + y over binaries with x + y >= 1.5: the start (1, 1) is feasible and optimal (2)
    m = Milp()
    x, y = m.add_binaries(2, cost=1.0)
    m.add_row([x, y], [1.0, 1.0], 1.5)
    res = m.solve(Budget(), 0.0, start=[1.0, 1.0])
    assert res.start_accepted is True and res.objective == 2.0
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
