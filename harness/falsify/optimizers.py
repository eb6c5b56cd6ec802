"""The optimizers of a search behind one ask/tell interface: any nevergrad optimizer, and uniform random
search (the baseline, with numpy). A point is (the space's values by key path, the adversary's vector
in [0, 1]^n). Both are deterministic given their seed and the sequence of tells, which is what makes a
search resumable: the driver asks again from the start and tells the logged results of evaluations
already flown.
"""
from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from harness.falsify.search_spec import Choice, FalsifyError, Integer, Uniform

EXTRA_MISSING = "harness falsify needs rtamt and nevergrad, which are not installed: pip install -e '.[falsify]'"
ADV = "__adversary__"


def require_extra() -> None:
    """A one-line FalsifyError when the falsify extra is missing."""
    try:
        import nevergrad  # noqa: F401
        import rtamt  # noqa: F401
    except ImportError:
        raise FalsifyError(EXTRA_MISSING) from None


def _python(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    return v


class RandomArm:
    """Uniform random search over the same space: every dimension independently uniform (integers and
    choices uniform over their values), the adversary's vector uniform in [0, 1]^n."""

    name = "random"

    def __init__(self, space: dict, adv_size: int, seed: int) -> None:
        self._space, self._n = space, adv_size
        self._rng = np.random.default_rng(seed)

    def ask(self) -> tuple[Any, dict[str, Any], np.ndarray | None]:
        pt: dict[str, Any] = {}
        for k, d in self._space.items():
            if isinstance(d, Uniform):
                pt[k] = float(self._rng.uniform(*d.uniform))
            elif isinstance(d, Integer):
                pt[k] = int(self._rng.integers(d.integer[0], d.integer[1] + 1))
            else:
                pt[k] = d.choice[int(self._rng.integers(len(d.choice)))]
        vec = self._rng.uniform(0.0, 1.0, self._n) if self._n else None
        return None, pt, vec

    def tell(self, handle: Any, loss: float) -> None:
        """Random search learns nothing."""


class NevergradArm:
    """A nevergrad optimizer (by its registry name) asked ``batch`` points at a time."""

    def __init__(self, name: str, space: dict, adv_size: int, seed: int, budget: int, batch: int) -> None:
        import nevergrad as ng

        if name not in ng.optimizers.registry:
            known = ", ".join(k for k in ("NGOpt", "CMA", "TwoPointsDE", "DE", "PSO", "OnePlusOne", "RandomSearch")
                              if k in ng.optimizers.registry)
            raise FalsifyError(f"optimizer.name: unknown optimizer {name!r}; allowed: random or a nevergrad "
                               f"optimizer, e.g. {known}")
        params: dict[str, Any] = {}
        for k, d in space.items():
            if isinstance(d, Uniform):
                params[k] = ng.p.Scalar(lower=d.uniform[0], upper=d.uniform[1])
            elif isinstance(d, Integer):
                params[k] = ng.p.Scalar(lower=d.integer[0], upper=d.integer[1]).set_integer_casting()
            elif isinstance(d, Choice):
                params[k] = ng.p.Choice(list(d.choice))
        if adv_size:
            params[ADV] = ng.p.Array(init=np.full(adv_size, 0.5), lower=0.0, upper=1.0)
        p = ng.p.Dict(**params)
        p.random_state.seed(seed % 2**32)
        self.name = name
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._opt = ng.optimizers.registry[name](parametrization=p, budget=budget, num_workers=batch)

    def suggest(self, vec: np.ndarray) -> None:
        """Make the next point asked the adversary's vec (the space at its initial values): the search
        starts from a known heuristic and can only improve on it."""
        value = dict(self._opt.parametrization.value)
        value[ADV] = np.asarray(vec, float)
        self._opt.suggest(value)

    def ask(self) -> tuple[Any, dict[str, Any], np.ndarray | None]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cand = self._opt.ask()
        val = dict(cand.value)
        vec = np.asarray(val.pop(ADV), float) if ADV in val else None
        return cand, {k: _python(v) for k, v in val.items()}, vec

    def tell(self, handle: Any, loss: float) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._opt.tell(handle, float(loss))


def make_arm(name: str, space: dict, adv_size: int, seed: int, budget: int, batch: int):
    if name == "random":
        return RandomArm(space, adv_size, seed)
    return NevergradArm(name, space, adv_size, seed, budget, batch)
