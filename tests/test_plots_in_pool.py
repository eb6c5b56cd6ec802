"""With both worlds the report's figures are drawn in the linear twin's process while this one writes the
recording: the same bytes as drawn here."""
from __future__ import annotations

import hashlib
from pathlib import Path

from harness import scenario as sc
from harness.execute import execute, prepare_run_dir

ROOT = Path(__file__).resolve().parents[1]


def _pngs(run_dir: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(run_dir.glob("*.png"))}


def test_figures_drawn_beside_the_recording_are_the_figures_drawn_here(tmp_path):
    scn = sc.load(ROOT / "scenarios/headon2.yaml", ["outputs.tlog=false"])
    beside = execute(scn, prepare_run_dir(tmp_path / "beside"), parallel=True)
    here = execute(scn, prepare_run_dir(tmp_path / "here"), parallel=False)
    assert set(_pngs(tmp_path / "beside")) == {"trajectories.png", "separation.png", "disturbance.png"}
    assert _pngs(tmp_path / "beside") == _pngs(tmp_path / "here")
    assert beside["timing"]["phases_s"].keys() == here["timing"]["phases_s"].keys()
