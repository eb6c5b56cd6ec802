"""truth.csv: the active samples of every aircraft in time order (by id within a time), three decimals,
an id that needs quoting quoted as the csv module quotes it."""
from __future__ import annotations

import csv
import io

import numpy as np

from harness.outputs.report import truth_csv
from harness.sim.results import Track, WorldResult


def _track(t, pos, vel, active) -> Track:
    return Track(t_s=np.asarray(t, float), pos_m=np.asarray(pos, float), vel_mps=np.asarray(vel, float),
                 active=np.asarray(active, bool))


def test_rows_are_the_active_samples_in_time_order_with_ids_quoted():
    t = [0.0, 0.1, 0.2]
    odd = 'b,"2"'
    w = WorldResult(world="linear", steps=[], tracks={
        odd: _track(t, [[1.23449, 2, 3], [-0.0, 5.0005, 6], [7, 8, 9]], [[0.1, 0.2, 0.3]] * 3, [True, True, False]),
        "a1": _track(t, [[10, 11, 12]] * 3, [[-1.0, np.nan, np.inf]] * 3, [False, True, True]),
    })
    text = truth_csv(w)
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["t_s", "aircraft", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"]
    assert [(r[0], r[1]) for r in rows[1:]] == [("0.000", odd), ("0.100", "a1"), ("0.100", odd), ("0.200", "a1")]
    assert rows[1][2:] == ["1.234", "2.000", "3.000", "0.100", "0.200", "0.300"]
    assert rows[3][2:5] == ["-0.000", "5.000", "6.000"]  # (5.0005 is 5.000499... in binary)
    assert rows[2][5:] == ["-1.000", "nan", "inf"]
    assert text.endswith("\n") and "\r" not in text
