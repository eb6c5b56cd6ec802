"""Run directories never mix: new or empty, --overwrite clears, unwritable places are one line, default
names are unique, a scenario name is a label, Ctrl-C keeps the partial run."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from harness.outputs.run_directory import default_run_dir, label_for_path, prepare_run_dir
from harness.scenario import model as sc

ROOT = Path(__file__).resolve().parents[2]
FAST = ["--world", "linear", "--quiet", "--trust-planner", "tests.user_planners", "--set",
        "planner.name=tests.user_planners:GoStraight", "--set", "outputs.recording=false", "--set", "outputs.plots=false"]


def _run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/headon2.yaml"), *args],
                          capture_output=True, text=True, cwd=cwd)


def test_non_empty_out_is_refused_and_overwrite_clears_it(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "jsbsim").mkdir()
    (out / "jsbsim" / "truth.csv").write_text("old run\n")
    p = _run("--out", str(out), *FAST)
    assert p.returncode == 2 and "not empty" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert (out / "jsbsim" / "truth.csv").exists()  # refused: nothing touched
    p = _run("--out", str(out), "--overwrite", *FAST)
    assert p.returncode == 0, p.stderr
    assert not (out / "jsbsim").exists() and (out / "linear" / "truth.csv").exists() and (out / "report.json").exists()


def test_overwrite_never_clears_through_a_symbolic_link(tmp_path):
    target = tmp_path / "precious"
    target.mkdir()
    (target / "thesis.tex").write_text("years of work\n")
    link = tmp_path / "run"
    link.symlink_to(target, target_is_directory=True)
    with pytest.raises(sc.ScenarioError, match="symbolic link to a non-empty directory"):
        prepare_run_dir(link, overwrite=True)
    assert (target / "thesis.tex").read_text() == "years of work\n"


def test_unwritable_out_is_one_line(tmp_path):
    f = tmp_path / "a_file"
    f.write_text("x")
    for out in (str(f), "/proc/harness-run"):
        p = _run("--out", out, *FAST)
        assert p.returncode == 2 and "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_default_names_are_unique_and_names_are_labels(tmp_path):
    scn = sc.load(ROOT / "scenarios/headon2.yaml", [f"outputs.dir={tmp_path}"])
    names = {default_run_dir(scn) for _ in range(50)}
    assert len(names) == 50 and all(p.parent == tmp_path for p in names)
    assert label_for_path("../../escape") == "escape" and "/" not in label_for_path("/abs/path")
    p = _run("--set", "name=../../escape", *FAST)
    assert p.returncode == 2 and "a label, not a path" in p.stderr


def _children(pid: int) -> list[int]:
    """Processes whose parent is pid (from /proc)."""
    kids = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            fields = dict(line.split(":\t", 1) for line in status.read_text().splitlines() if ":\t" in line)
        except OSError:
            continue
        if fields.get("PPid", "").strip() == str(pid):
            kids.append(int(status.parent.name))
    return kids


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text().split("State:", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"  # a zombie has ended; only its parent's reaping is left


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc; the parent-death signal is Linux's")
def test_kill_9_of_a_run_takes_its_twin_process_with_it(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/cross5.yaml"), "--out",
                             str(tmp_path / "run"), "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            cwd=ROOT)
    end = time.monotonic() + 120
    kids: list[int] = []
    while len(kids) < 2 and time.monotonic() < end and proc.poll() is None:  # the resource tracker and the twin
        time.sleep(0.2)
        kids = _children(proc.pid)
    assert kids, "the run started no child process"
    proc.kill()
    proc.wait()
    end = time.monotonic() + 20
    while any(_alive(k) for k in kids) and time.monotonic() < end:
        time.sleep(0.2)
    assert not [k for k in kids if _alive(k)], "children outlived their killed parent"


def _interrupt_a_run(tmp_path: Path, sig: int) -> None:
    """Start cross5's JSBSim world, send sig once it is flying: the interrupted line, exit 130, PARTIAL kept."""
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/cross5.yaml"), "--out",
                             str(out), "--world", "jsbsim", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT)
    end = time.monotonic() + 120
    while not (out / "PARTIAL").exists() and time.monotonic() < end:
        time.sleep(0.1)
    time.sleep(1.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert (out / "PARTIAL").exists() and not (out / "report.json").exists()


@pytest.mark.slow
def test_sigterm_ends_a_run_as_ctrl_c_does(tmp_path):
    _interrupt_a_run(tmp_path, signal.SIGTERM)


def test_ctrl_c_keeps_the_partial_run_and_exits_130(tmp_path):
    _interrupt_a_run(tmp_path, signal.SIGINT)


def test_a_reader_that_goes_away_is_no_internal_error(tmp_path):
    """`harness run ... | head`: when stdout's reader has gone, the run says nothing more and exits as
    SIGPIPE would (141), without an 'internal error' line; the run itself is complete."""
    r, w = os.pipe()
    os.close(r)  # the reader is gone before the first line
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/headon2.yaml"),
                        "--out", str(out), *FAST], stdout=w, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    os.close(w)
    assert p.returncode == 141 and p.stderr == "", p.stderr
    assert (out / "report.json").exists()
