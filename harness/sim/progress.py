"""Progress of a run on stderr, in simulated seconds: a tqdm bar per world on a terminal, plain
periodic lines when stderr is a file or a pipe (a log of carriage returns helps nobody).

A bar ends when its world ends, at 100 %, wherever the run stopped (aircraft arrive long before
``duration_s``); while the first plans are being solved (the initialising solve can take seconds) it
says so instead of showing a rate and an ETA that mean nothing yet.
"""
from __future__ import annotations

import sys
import time


class Progress:
    """progress(t_s) after each planner step; note(text) for a status line; close() at the end.
    world: the label; duration_s: the run's upper bound (s)."""

    def __init__(self, world: str, duration_s: float, stream=None, interval_s: float = 10.0) -> None:
        self.world, self.total = world, float(duration_s)
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval_s = interval_s
        self.t = 0.0
        self.wall0 = time.perf_counter()
        self._last_line = -1e9
        self.bar = None
        if self.tty:
            from tqdm import tqdm

            self.bar = tqdm(total=round(self.total), desc=f"{world:>9}", unit="sim s", file=self.stream, leave=True,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} sim s [{elapsed}<{remaining}]{postfix}")
        self.note("solving the initial plans")

    def note(self, text: str) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(text)
        elif text:
            self._line(text)

    def __call__(self, t_s: float) -> None:
        self.t = t_s
        if self.bar is not None:
            n = int(t_s)
            if n > self.bar.n:
                self.bar.set_postfix_str("")
                self.bar.update(n - self.bar.n)
        elif time.perf_counter() - self._last_line >= self.interval_s:
            self._line()

    def _line(self, text: str = "") -> None:
        self._last_line = time.perf_counter()
        pct = 100.0 * self.t / self.total if self.total > 0 else 100.0
        print(f"{self.world}: t = {self.t:.0f} of at most {self.total:.0f} sim s ({pct:.0f} %), "
              f"{time.perf_counter() - self.wall0:.0f} s wall" + (f"; {text}" if text else ""), file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            # the world is done: the bar ends at 100 %, with where it stopped
            self.bar.total = max(int(self.t), 1)
            self.bar.n = self.bar.total
            self.bar.set_postfix_str(f"done at t = {self.t:.0f} s")
            self.bar.close()
        else:
            print(f"{self.world}: done at t = {self.t:.0f} s, {time.perf_counter() - self.wall0:.0f} s wall",
                  file=self.stream, flush=True)
