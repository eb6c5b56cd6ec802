"""`harness run --trust-planner MODULE` finds MODULE in the current directory, as a user who wrote it there
expects (the installed `harness` script's sys.path holds only the script's own directory)."""
from __future__ import annotations

import shutil
import sys
from pathlib import Path

from harness.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_a_trusted_module_in_the_current_directory_is_found(tmp_path, monkeypatch, capsys):
    shutil.copy(ROOT / "tests" / "user_planners.py", tmp_path / "my_planner_here.py")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", ".", str(tmp_path))])
    args = ["run", str(ROOT / "scenarios/headon2.yaml"), "--world", "linear", "--quiet", "--exit-zero",
            "--set", "planner.name=my_planner_here:GoStraight", "--set", "simulation.duration_s=10",
            "--set", "outputs.recording=false", "--set", "outputs.plots=false", "--out", str(tmp_path / "run")]
    assert main(args) == 2  # not trusted: a scenario file is data
    assert "--trust-planner my_planner_here" in capsys.readouterr().err
    assert main([*args, "--trust-planner", "my_planner_here"]) == 0
    assert (tmp_path / "run" / "report.json").is_file()
