"""``classify``: the kind of a steady state from its period and top Lyapunov exponent
(paper 4.5-4.8: a positive exponent is chaos, zero within the tolerance a quasi-periodic
torus, negative with no period found a long period)."""

from __future__ import annotations

import math

import pytest

from geardyn.analysis.classify import classify, motion
from geardyn.dynamics.codes import Status


@pytest.mark.parametrize("period, tle, kind", [
    (1, None, "period-1"),
    (3, 0.5, "period-3"),                       # a detected period wins over the exponent
    (None, None, "non-periodic"),
    (-1, None, "non-periodic"),
    (0, math.nan, "non-periodic"),
    (-1, 2e-3, "chaotic"),
    (-1, 1e-3, "quasi-periodic"),               # the bounds +-tol are quasi-periodic
    (-1, 0.0, "quasi-periodic"),
    (-1, -1e-3, "quasi-periodic"),
    (-1, -2e-3, "long-period"),
])
def test_kinds(period, tle, kind):
    assert classify(period, tle) == kind


def test_tolerance():
    assert classify(-1, 0.05, tol=0.1) == "quasi-periodic"
    assert classify(-1, 0.05, tol=0.01) == "chaotic"
    assert classify(-1, -0.05, tol=0.01) == "long-period"


@pytest.mark.parametrize("period, tle, disengaged, back, label", [
    (1, None, False, False, "period-1"),
    (2, None, True, False, "period-2 with disengagement"),
    (3, None, True, True, "period-3 with disengagement and tooth back contact"),
    (None, None, True, False, "non-periodic with disengagement"),
    (None, 0.5, False, True, "chaotic with tooth back contact"),
])
def test_motion_labels(period, tle, disengaged, back, label):
    assert motion(Status.OK, period, tle, disengaged, back) == label


def test_a_failed_run_is_labelled_by_its_status():
    assert motion(Status.DIVERGED, 1) == "failed (diverged)"
    assert motion(Status.STEP_UNDERFLOW, None, 0.5, True) == "failed (step_underflow)"
