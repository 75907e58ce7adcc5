"""The branches continued from one window of a sweep (geardyn.analysis.refine.
_window_branches), on analytic maps standing in for the gear model's stroboscopic map, so
that every orbit is known by hand and each branch takes milliseconds.

References (by hand):
- The quadratic map x -> p - x^2 (with y -> y / 2): its fixed point x* = (sqrt(1 + 4p) - 1) / 2
  doubles at p = 3/4 (multiplier -2 x* = -1); beyond it the period-2 orbit is
  x = (1 +- sqrt(4p - 3)) / 2, i.e. p = 3/4 + (x - 1/2)^2. A window of period 2 is followed
  on the period-2 map with the period-1 map as its parent (the orbit it doubled from, where
  the branch ends if it rejoins it: Branch.parent records that period, 2 / 2 = 1); a window
  of period 1 (odd) has no parent.
- The steep line x -> (x + 40 p) / 2: the fixed point x* = 40 p, multiplier 1/2. Over a half
  range h of p the branch is sqrt(1 + 40^2) h ~ 40 h long, and a continuation step is at
  most 0.05 h (analysis.continuation), so it needs more than 800 points to reach the end of
  the window: each branch of a window is cut at refine.WINDOW_POINTS ("the most points of
  each branch") instead.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.analysis import refine
from geardyn.analysis.orbits import MapPoint
from geardyn.analysis.sweep import SweepResult
from geardyn.dynamics.codes import Status
from geardyn.parameters.dimensionless import DimensionlessParameters

BASE = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2)
SLOPE = 40.0


class _Quadratic:
    """The k-th iterate of (x, y) -> (p - x^2, y / 2), built as refine builds a GearMap."""

    def __init__(self, model, base, vary, period=1):
        self.period = period

    def __call__(self, x, p):
        x, m = np.array(x, dtype=float), np.eye(2)
        for _ in range(self.period):
            m = np.diag([-2.0 * x[0], 0.5]) @ m
            x = np.array([p - x[0] ** 2, 0.5 * x[1]])
        return MapPoint(x, m, Status.OK)


class _Steep(_Quadratic):
    """(x, y) -> ((x + 40 p) / 2, y / 2): the fixed point (40 p, 0)."""

    def __call__(self, x, p):
        x, m = np.array(x, dtype=float), np.eye(2)
        for _ in range(self.period):
            x = np.array([0.5 * (x[0] + SLOPE * p), 0.5 * x[1]])
            m = np.diag([0.5, 0.5]) @ m
        return MapPoint(x, m, Status.OK)


def _sweep(values, periods, first_points) -> SweepResult:
    n = len(values)
    poincare = np.zeros((n, 4, 2))
    poincare[:, :, 0] = np.asarray(first_points)[:, None]
    return SweepResult(vary="damping", values=np.asarray(values, dtype=float), poincare=poincare,
                       period=np.asarray(periods, dtype=np.int64), tle=np.full(n, math.nan),
                       status=np.zeros(n, dtype=np.int64), impacts_per_period=np.zeros(n),
                       double_zone_share=np.full(n, math.nan), state_fractions=np.zeros((n, 3)),
                       response=np.zeros((n, 6)), direction="fixed")


#: A sweep of the quadratic map: period 1 up to 0.7, period 2 from 0.8 (the doubling at 0.75).
VALUES = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]
PERIODS = [1, 1, 1, 2, 2, 2, 2]
POINTS = [(math.sqrt(1 + 4 * p) - 1) / 2 if k == 1 else (1 + math.sqrt(4 * p - 3)) / 2 for p, k in zip(VALUES, PERIODS)]


@pytest.fixture
def quadratic(monkeypatch):
    monkeypatch.setattr(refine, "GearMap", _Quadratic)
    return _sweep(VALUES, PERIODS, POINTS)


def test_a_period_two_window_is_followed_with_its_period_one_parent(quadratic):
    branches = refine._window_branches(None, BASE, quadratic, (3, 6), refine.MAX_PERIOD)
    assert len(branches) == 2                       # from 0.9 towards 0.7 and towards 1.1
    for b in branches:
        assert b.period == 2 and b.parent == 1
        x, p = b.points[:, 0], b.values
        np.testing.assert_allclose(p, 0.75 + (x - 0.5) ** 2, atol=1e-8)     # on the period-2 orbit


def test_a_period_one_window_has_no_parent(quadratic):
    branches = refine._window_branches(None, BASE, quadratic, (0, 2), refine.MAX_PERIOD)
    assert branches and all(b.period == 1 and b.parent is None for b in branches)
    doubling = [f for b in branches for f in b.bifurcations if f.kind == "period-doubling"]
    assert [f.value for f in doubling] == pytest.approx([0.75], abs=1e-7)


def test_each_branch_of_a_window_is_cut_at_the_most_points(monkeypatch):
    monkeypatch.setattr(refine, "GearMap", _Steep)
    values = np.linspace(0.0, 1.0, 5)
    result = _sweep(values, [1] * 5, SLOPE * values)
    branches = refine._window_branches(None, BASE, result, (0, 4), refine.MAX_PERIOD)
    assert len(branches) == 2                       # from 0.5 towards 0 and towards 1
    for b in branches:
        assert b.values.size == refine.WINDOW_POINTS and b.end == f"the most points ({refine.WINDOW_POINTS})"
        np.testing.assert_allclose(b.points[:, 0], SLOPE * b.values, atol=1e-8)
        assert 0.0 < b.values.min() and b.values.max() < 1.0            # neither end of the window reached
