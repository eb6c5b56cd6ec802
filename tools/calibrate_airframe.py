#!/usr/bin/env python
"""Measure an airframe's disturbance bound and envelope for the planner: ``harness calibrate`` stand-alone.

    python tools/calibrate_airframe.py c172p [--turbulence 3 --windspeed 7.7] [--T 5] [--seed 0] [--no-write]

Same options and output as ``harness calibrate`` (harness/airframe_calibration.py documents them).
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a source tree without install

from harness.airframe_calibration import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main())
