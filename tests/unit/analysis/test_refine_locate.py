"""Bisection of a jump stopped by a failed run (geardyn.analysis.refine.locate, issue 24).

Reference (by hand, from ``Located``'s docstring: ``value`` the middle of the final bracket
[low, high], ``exact`` False when a third state stopped the bisection): a stand-in sweep
whose attractor sits at x = 0 below 0.35 and at x = 1 above 0.40, and whose runs fail (x
NaN) in between, has a jump between its grid values 0 and 1. The bisection runs 0.5 (x = 1:
the bracket becomes [0, 0.5]), 0.25 (x = 0: [0.25, 0.5]) and 0.375, where the run fails: it
stops there with the bracket [0.25, 0.5], its middle 0.375, after 3 steps.
"""

from __future__ import annotations

import math

import numpy as np

import geardyn.analysis.refine as refine
from geardyn.analysis.refine import Located, locate
from geardyn.analysis.sweep import SweepResult
from geardyn.parameters.dimensionless import DimensionlessParameters


def _result(values, x) -> SweepResult:
    n = len(values)
    poincare = np.zeros((n, 1, 2))
    poincare[:, 0, 0] = x
    return SweepResult(vary="omega", values=np.asarray(values, dtype=float), poincare=poincare,
                       period=np.ones(n, dtype=np.int64), tle=np.full(n, math.nan), status=np.zeros(n, dtype=np.int64),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, math.nan),
                       state_fractions=np.zeros((n, 3)), response=np.zeros((n, 6)), direction="fixed")


def _attractor(v: float) -> float:
    return 0.0 if v < 0.35 else (1.0 if v > 0.40 else math.nan)


def test_a_failed_run_stops_the_bisection_of_a_jump_at_the_middle_of_its_bracket(monkeypatch):
    monkeypatch.setattr(refine, "sweep", lambda model, base, vary, values, **kw: [_result(values, [_attractor(values[0])])])
    base = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2)
    located = locate(None, base, _result([0.0, 1.0], [0.0, 1.0]), {"value": 0.5, "kind": "jump"}, 10, 4)
    assert located == Located(0.375, 0.25, 0.5, 3, False)
