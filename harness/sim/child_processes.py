"""The harness's worker processes: spawned (never forked: the parent holds HiGHS and JSBSim state a fork
must not share), and ended with their parent.

A run flies its linear twin in a child process and campaigns fly runs in a pool of them; if the parent is
killed outright (kill -9, an out-of-memory kill) nothing would tell them, and they would fly on for minutes
with nobody to read their result. On Linux each child asks the kernel to kill it when its parent goes
(prctl PR_SET_PDEATHSIG); elsewhere it is a no-op. Pools are created and filled from the main thread, which
lives as long as the process, so the signal fires only when the process itself ends.
"""
from __future__ import annotations

import multiprocessing
import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor

_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def die_with_parent(parent_pid: int) -> None:
    """In a child process of ``parent_pid``: be killed (SIGKILL) when the parent dies (Linux; elsewhere
    nothing). A parent that died while this child was still starting is caught by its pid."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent_pid:  # gone before the request: the kernel will not send it now
        os._exit(1)


def spawn_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes that end with this one."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=die_with_parent, initargs=(os.getpid(),))
