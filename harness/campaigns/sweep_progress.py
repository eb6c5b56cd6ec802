"""Progress over a sweep's runs with an ETA: a tqdm bar on a terminal, one plain line per finished run
otherwise (a log file or a CI console gets readable lines, not carriage returns)."""
from __future__ import annotations

import sys
import time
from typing import IO, Any


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def describe(rec: dict[str, Any]) -> str:
    """A finished run in a few words: its key and each world's verdict, or its failure."""
    if rec.get("failure"):
        return f"{rec['key']}: FAILED {rec['failure'][:120]}"
    worlds = ", ".join(f"{w} {d['verdict']}" for w, d in rec.get("worlds", {}).items())
    return f"{rec['key']}: {worlds}"


class RunProgress:
    """total: runs in the campaign; done / failed: already finished before this session (resume)."""

    def __init__(self, total: int, done: int = 0, failed: int = 0, stream: IO[str] | None = None,
                 quiet: bool = False) -> None:
        self.stream = stream or sys.stderr
        self.total, self.done, self.failed = total, done, failed
        self.start_done = done
        self.t0 = time.monotonic()
        self.quiet = quiet
        self.bar = None
        if not quiet and getattr(self.stream, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=done, desc="sweep", unit="run", file=self.stream,
                            )

    def eta_s(self) -> float | None:
        """Seconds left at this session's pace (None before the first run of the session finishes)."""
        n = self.done - self.start_done
        if n <= 0:
            return None
        return (time.monotonic() - self.t0) / n * (self.total - self.done)

    def update(self, rec: dict[str, Any]) -> None:
        self.done += 1
        self.failed += bool(rec.get("failure"))
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.set_postfix_str(f"failed {self.failed}", refresh=False)
            self.bar.update(1)
            return
        eta = self.eta_s()
        print(f"sweep {self.done}/{self.total} ({self.failed} failed, elapsed {_hms(time.monotonic() - self.t0)}, "
              f"eta {_hms(eta) if eta is not None else '?'}): {describe(rec)}", file=self.stream, flush=True)

    def note(self, text: str) -> None:
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
