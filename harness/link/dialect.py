"""Make the harness's dialect usable by pymavlink's own tools (mavlogdump.py, MAVProxy).

pymavlink's tools load a dialect by name from its package (``--dialect harness_link`` imports
``pymavlink.dialects.v20.harness_link``) and, if that fails, try to generate it from an XML of that name
beside it; without either, ``mavlogdump.py --dialect harness_link`` ends in a traceback and plain
``mavlogdump.py`` shows the plan chunks as UNKNOWN_42950. ``pip install -e .`` cannot put a file into
another package, so one command does it, once per environment (again after upgrading pymavlink):

    python -m harness.link.dialect install     # then: mavlogdump.py --dialect harness_link run/link.tlog
    python -m harness.link.dialect check       # exit 0 if the installed copy is this checkout's

It copies the committed ``mavlink_dialect.py`` as ``harness_link.py`` and ``harness_link.xml`` (which
includes common.xml, already there) into pymavlink's ``dialects/v20``; ``--target DIR`` installs
elsewhere. Nothing else in pymavlink changes; removing the two files undoes it.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from harness.link.gen_dialect import DIALECT_NAME, OUT, XML, pymavlink_definitions


def _files(target: Path) -> list[tuple[Path, Path]]:
    return [(OUT, target / f"{DIALECT_NAME}.py"), (XML, target / f"{DIALECT_NAME}.xml")]


def installed(target: Path | None = None) -> bool:
    """True if ``target`` (default: pymavlink's dialects/v20) holds this checkout's dialect, byte for byte."""
    target = pymavlink_definitions() if target is None else Path(target)
    return all(dst.is_file() and dst.read_bytes() == src.read_bytes() for src, dst in _files(target))


def install(target: Path | None = None) -> list[Path]:
    """Copy the dialect module and its XML into ``target`` (default: pymavlink's dialects/v20); each
    file is replaced atomically. Returns the paths written. Raises OSError if the directory is not
    writable (install into a virtual environment you own, or pass another target)."""
    target = pymavlink_definitions() if target is None else Path(target)
    written = []
    for src, dst in _files(target):
        fd, tmp = tempfile.mkstemp(prefix=f".{dst.name}.", dir=target)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(src.read_bytes())
            os.chmod(tmp, 0o644)
            os.replace(tmp, dst)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        written.append(dst)
    # A stale compiled copy of an older install must not shadow the new source.
    for pyc in (target / "__pycache__").glob(f"{DIALECT_NAME}.*.pyc"):
        pyc.unlink(missing_ok=True)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m harness.link.dialect", description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=("install", "check", "path"))
    ap.add_argument("--target", type=Path, default=None, help="directory to install into (default: pymavlink's dialects/v20)")
    a = ap.parse_args(argv)
    target = pymavlink_definitions() if a.target is None else a.target
    if a.action == "path":
        print(target / f"{DIALECT_NAME}.py")
        return 0
    if a.action == "check":
        ok = installed(target)
        print(f"{target / (DIALECT_NAME + '.py')}: {'up to date' if ok else 'missing or stale (run: python -m harness.link.dialect install)'}")
        return 0 if ok else 1
    try:
        for p in install(target):
            print(p)
    except OSError as exc:
        print(f"cannot install into {target}: {exc.strerror}; pass --target DIR or use an environment you own",
              file=sys.stderr)
        return 2
    print(f"now: mavlogdump.py --dialect {DIALECT_NAME} LOG.tlog  (MAVProxy: mavproxy.py --dialect {DIALECT_NAME} ...)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
