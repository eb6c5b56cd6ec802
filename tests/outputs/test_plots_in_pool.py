"""With both worlds the report's figures are drawn in the linear twin's process while this one writes the
recording: the same bytes as drawn here."""
from __future__ import annotations

import hashlib
from pathlib import Path

from harness.outputs.run_directory import execute, prepare_run_dir
from harness.scenario import model as sc

ROOT = Path(__file__).resolve().parents[2]


def _pngs(run_dir: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(run_dir.glob("*.png"))}


def test_figures_drawn_beside_the_recording_are_the_figures_drawn_here(tmp_path):
    scn = sc.load(ROOT / "scenarios/headon2.yaml", ["outputs.tlog=false"])
    beside = execute(scn, prepare_run_dir(tmp_path / "beside"), parallel=True)
    here = execute(scn, prepare_run_dir(tmp_path / "here"), parallel=False)
    assert set(_pngs(tmp_path / "beside")) == {"trajectories.png", "separation.png", "disturbance.png"}
    assert _pngs(tmp_path / "beside") == _pngs(tmp_path / "here")
    assert beside["timing"]["phases_s"].keys() == here["timing"]["phases_s"].keys()


def test_the_tight_layout_leaves_no_engine_and_the_same_pixels():
    """harness.outputs.plots lays a figure out as fig.tight_layout() does, without the layout engine tight_layout
    leaves behind (with one, savefig draws the figure twice): the same subplot parameters, the same PNG."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from harness.outputs.plots import _tight

    def fig_and_png(layout):
        fig, axes = plt.subplots(2, 1, figsize=(8, 5))
        for ax in axes:
            ax.plot([0, 1, 2], [3, 1, 2], label="a long legend label")
            ax.set_ylabel("separation (m)")
            ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
        layout(fig)
        pars = (fig.subplotpars.left, fig.subplotpars.right, fig.subplotpars.bottom, fig.subplotpars.top,
                fig.subplotpars.hspace)
        engine = fig.get_layout_engine()
        buf = io.BytesIO()
        fig.savefig(buf, dpi=60, format="png")
        plt.close(fig)
        return pars, engine, buf.getvalue()

    ours, theirs = fig_and_png(_tight), fig_and_png(lambda f: f.tight_layout())
    assert ours[1] is None and theirs[1] is not None
    assert ours[0] == theirs[0] and ours[0] != (0.125, 0.9, 0.11, 0.88, 0.2)  # laid out, not the defaults
    assert ours[2] == theirs[2]
