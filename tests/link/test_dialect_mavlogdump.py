"""pymavlink's own mavlogdump.py decodes the harness's plan chunks once the dialect is installed with
``python -m harness.link.dialect install``, and fails (as a user sees it today) before.

The install goes into a private overlay of the installed pymavlink (a tree of symlinks to it with a real
``dialects/v20`` directory, first on PYTHONPATH), so the test exercises the real command, its default
target and the real mavlogdump.py without touching the environment's pymavlink.
"""
from __future__ import annotations

import importlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from harness.link import DEFAULT_GCS_SYSTEM_ID
from tests.link.test_link import fly, make

ROOT = Path(__file__).resolve().parents[2]


def _overlay(site: Path) -> Path:
    """site/pymavlink: symlinks to the installed pymavlink, with dialects/ and dialects/v20/ real dirs."""
    real = Path(importlib.import_module("pymavlink").__path__[0])

    def mirror(src: Path, dst: Path, real_dirs: list[str]) -> None:
        dst.mkdir(parents=True)
        for e in src.iterdir():
            if real_dirs and e.is_dir() and e.name == real_dirs[0]:
                mirror(e, dst / e.name, real_dirs[1:])
            elif not e.name.startswith("harness_link"):  # an install into the real pymavlink stays out
                (dst / e.name).symlink_to(e)

    mirror(real, site / "pymavlink", ["dialects", "v20"])
    return site / "pymavlink" / "dialects" / "v20"


def _env(site: Path) -> dict:
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(ROOT)]), "PYTHONDONTWRITEBYTECODE": "1"}


def _mavlogdump(env, *args):
    exe = shutil.which("mavlogdump.py")
    cmd = [exe] if exe else [sys.executable, "-m", "pymavlink.tools.mavlogdump"]
    return subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=120, env=env)


def test_mavlogdump_decodes_plan_chunks_after_the_dialect_is_installed(tmp_path):
    ids = ("A1", "A2")
    net = make(tmp_path, ids=ids)
    fly(net, ids, 6.0)  # plans at 0 and 5 s, echoed back
    net.close()
    tlog = str(tmp_path / "link.tlog")
    site = tmp_path / "site"
    v20 = _overlay(site)
    env = _env(site)

    before = _mavlogdump(env, "--dialect", "harness_link", tlog)
    assert before.returncode != 0 and "harness_link" in before.stderr  # the traceback users got

    r = subprocess.run([sys.executable, "-m", "harness.link.dialect", "install"], capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (v20 / "harness_link.py").is_file() and not (v20 / "harness_link.py").is_symlink()
    check = subprocess.run([sys.executable, "-m", "harness.link.dialect", "check"], capture_output=True, text=True,
                           env=env, cwd=tmp_path, timeout=120)
    assert check.returncode == 0, check.stdout

    out = _mavlogdump(env, "--dialect", "harness_link", "--types", "HARNESS_PLAN_CHUNK", "--format", "json",
                      "--show-source", tlog)
    assert out.returncode == 0, out.stderr[-2000:]
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    # 2 aircraft x 2 plans x 4 chunks (16 samples, 4 per chunk), each sent down and echoed back.
    assert len(rows) == 32
    down = [r for r in rows if r["meta"]["srcSystem"] == DEFAULT_GCS_SYSTEM_ID]
    up = [r for r in rows if r["meta"]["srcSystem"] in (1, 2)]
    assert len(down) == len(up) == 16
    from harness.link.link_bench import straight_plan

    for r in rows:
        d = r["data"]
        sysid = d["plan_system"]
        t0 = d["t0_usec"] * 1e-6
        plan = straight_plan(ids[sysid - 1], sysid - 1, t0)
        f, k = d["first_sample"], d["n_valid"]
        np.testing.assert_array_equal(np.array(d["x"][:k]), plan.positions_m[f:f + k, 0])
        np.testing.assert_array_equal(np.array(d["y"][:k]), plan.positions_m[f:f + k, 1])
        assert d["n_samples"] == 16 and d["dt_usec"] == 5_000_000 and d["arrival_step"] == 255
    assert {r["data"]["target_system"] for r in up} == {0} and {r["data"]["target_system"] for r in down} == {1, 2}
    shown = _mavlogdump(env, "--dialect", "harness_link", tlog)
    assert shown.returncode == 0 and "UNKNOWN_42950" not in shown.stdout and "HARNESS_PLAN_CHUNK" in shown.stdout


def test_install_into_an_unusable_target_is_one_line(tmp_path):
    target = tmp_path / "a-file"
    target.write_text("not a directory")
    r = subprocess.run([sys.executable, "-m", "harness.link.dialect", "install", "--target", str(target)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "cannot install" in r.stderr, r.stderr
