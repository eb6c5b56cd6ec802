"""The MILP container's matrix paths: the row-wise form handed to HiGHS and the numpy product agree with
scipy's column-wise matrix to the last bit (the MIP start's big-M decisions depend on A @ x), and a
model whose entries repeat a (row, column) is still solved as scipy sums it."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.milp.container import Budget, Milp


def _random_model(rng: np.random.Generator, n_rows: int, n_cols: int, density: float, duplicates: bool) -> Milp:
    m = Milp()
    m.add_vars(n_cols, lb=-10.0, ub=10.0, cost=rng.normal(size=n_cols))
    for _i in range(n_rows):
        k = max(1, int(density * n_cols))
        cols = rng.choice(n_cols, size=k, replace=duplicates)
        m.add_row(cols, rng.normal(size=k), lo=-5.0, hi=5.0)
    return m


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_rows=st.integers(1, 40), n_cols=st.integers(1, 30),
       density=st.floats(0.05, 0.9))
def test_product_is_scipys_product_bit_for_bit(seed, n_rows, n_cols, density):
    rng = np.random.default_rng(seed)
    m = _random_model(rng, n_rows, n_cols, density, duplicates=False)
    x = rng.normal(size=n_cols) * 10.0 ** rng.integers(-3, 4, size=n_cols)
    assert m._rowwise() is not None
    assert np.array_equal(m.product(x), m.matrix() @ x)


def test_block_rows_out_of_order_are_sorted_by_row():
    m = Milp()
    m.add_vars(3)
    m.add_rows([1, 0, 1, 0], [2, 0, 0, 1], [4.0, 1.0, 3.0, 2.0], lo=[0.0, 0.0], hi=[1.0, 1.0])
    starts, cols, vals, _ = m._rowwise()
    assert starts.tolist() == [0, 2, 4]
    assert cols.tolist() == [0, 1, 0, 2] and vals.tolist() == [1.0, 2.0, 3.0, 4.0]


def test_repeated_entries_are_summed_like_scipy_in_product_and_solve():
    m = Milp()
    x = m.add_vars(2, lb=0.0, ub=10.0, cost=[-1.0, -1.0])
    # x0 + x0 + x1 <= 4 written with the x0 entry twice: 2 x0 + x1 <= 4
    m.add_row([x[0], x[0], x[1]], [1.0, 1.0, 1.0], hi=4.0)
    m.add_row([x[1]], [1.0], hi=1.0)
    assert m._rowwise() is None
    assert np.array_equal(m.product(np.array([1.0, 2.0])), np.array([4.0, 2.0]))
    res = m.solve(Budget(), mip_rel_gap=0.0)
    assert res.x is not None
    np.testing.assert_allclose(res.x, [1.5, 1.0], atol=1e-9)


def test_rowwise_and_columnwise_models_solve_alike():
    rng = np.random.default_rng(3)
    m = _random_model(rng, 25, 12, 0.4, duplicates=False)
    b = m.add_binaries(4, cost=rng.normal(size=4))
    m.add_row(b, np.ones(4), lo=1.0, hi=2.0)
    res = m.solve(Budget(), mip_rel_gap=0.0)
    assert res.x is not None
    assert m.violation(res.x) < 1e-6
    # the same model with one entry split in two (so it goes column-wise, through scipy)
    m2 = _random_model(np.random.default_rng(3), 25, 12, 0.4, duplicates=False)
    b2 = m2.add_binaries(4, cost=np.array(m.cost[-4:]))
    m2.add_row(np.r_[b2, b2[:1]], np.r_[np.ones(4), 0.0], lo=1.0, hi=2.0)
    assert m2._rowwise() is None
    res2 = m2.solve(Budget(), mip_rel_gap=0.0)
    assert res2.x is not None
    assert abs(res2.objective - res.objective) < 1e-7
