"""`harness view RUN`: open a run's recording in the rerun viewer that ships with rerun-sdk.

The viewer is the ``rerun`` executable installed with the rerun-sdk wheel (the same version that wrote
the file). With no display (Linux without DISPLAY or WAYLAND_DISPLAY, e.g. over ssh or in CI) nothing
is started: the command to run on a machine with a display is printed instead, with the web-viewer
alternative.
"""
from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TextIO

from harness.outputs.recording.recorder import RECORDING_NAME


def find_recording(run: str | os.PathLike) -> Path:
    """The .rrd of a run: ``<run>/recording.rrd``, or ``run`` itself when it is an .rrd file."""
    p = Path(run)
    return p if p.suffix == ".rrd" and not p.is_dir() else p / RECORDING_NAME


def viewer_command(rrd: Path) -> list[str]:
    """argv that opens rrd in the native viewer: the ``rerun`` next to this Python, else on PATH,
    else ``python -m rerun`` (the wheel's entry point)."""
    here = Path(sys.executable).parent / "rerun"
    exe = str(here) if here.is_file() else shutil.which("rerun")
    base = [exe] if exe else [sys.executable, "-m", "rerun"]
    return base + [str(rrd)]


def has_display(env: Mapping[str, str] | None = None, platform: str | None = None) -> bool:
    """True where a native window can open: macOS and Windows always, elsewhere with X11 or Wayland."""
    env = os.environ if env is None else env
    platform = sys.platform if platform is None else platform
    if platform == "darwin" or platform.startswith("win"):
        return True
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def view(run_dir: str, *, wait: bool = True, env: Mapping[str, str] | None = None,
         out: TextIO | None = None, err: TextIO | None = None) -> int:
    """Open <run_dir>/recording.rrd (or run_dir when it is an .rrd) in the rerun viewer.

    Returns the viewer's exit code (0 when wait=False and it started); 0 after printing the command
    when there is no display; 2 with a one-line error when there is no recording.
    """
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    rrd = find_recording(run_dir)
    if not rrd.is_file():
        print(f"harness view: no recording at {rrd}", file=err)
        return 2
    cmd = viewer_command(rrd.resolve())
    shown = " ".join(shlex.quote(c) for c in cmd)
    if not has_display(env):
        print(f"no display here; to view the recording run:\n  {shown}\n"
              f"or in a browser: {shown} --web-viewer", file=out)
        return 0
    try:
        if wait:
            return subprocess.call(cmd, env=None if env is None else dict(env))
        subprocess.Popen(cmd, env=None if env is None else dict(env), start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return 0
    except OSError as exc:
        print(f"harness view: cannot start the viewer ({exc}); run: {shown}", file=err)
        return 1


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 1:
        print("usage: python -m harness.outputs.view RUN_DIR", file=sys.stderr)
        return 2
    return view(args[0])


if __name__ == "__main__":
    sys.exit(main())
