"""WallClockPacer (--realtime) on a clock the test drives: simulated time t is reached no earlier than
t - t_first seconds after the first call, and a loop already behind is never made to wait."""
from harness.link import pacing
from harness.link.pacing import WallClockPacer


class _Clock:
    """A monotonic clock that moves only when the code sleeps or the test says work took time (s)."""

    def __init__(self) -> None:
        self.now = 100.0
        self.sleeps: list[float] = []

    def monotonic(self) -> float:
        return self.now

    def sleep(self, s: float) -> None:
        self.sleeps.append(s)
        self.now += s


def test_the_pacer_sleeps_exactly_what_the_simulation_is_ahead(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(pacing, "time", clock)
    p = WallClockPacer()
    p.pace(10.0)  # the first call sets the origin: simulated 10 s = wall 100 s
    assert clock.sleeps == []
    p.pace(11.0)  # 1 s of simulation, no work time: wait 1 s
    clock.now += 0.2  # 0.2 s of work
    p.pace(11.5)  # 0.5 s more of simulation, 0.2 s of it spent working: wait 0.3 s
    clock.now += 2.0  # a slow step: the wall clock is now 1.7 s past simulated 11.5 s
    p.pace(12.0)  # behind: no wait
    assert [round(s, 12) for s in clock.sleeps] == [1.0, 0.3]
    assert clock.now == 100.0 + 1.0 + 0.2 + 0.3 + 2.0
