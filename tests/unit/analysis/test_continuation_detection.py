"""What a continued branch reports: the stability on both sides of a change of the impact
sequence, when two located values are one, and the end of a switched branch where it
rejoins its parent (geardyn.analysis.continuation: follow, _locate_change, _near, _on).

References (closed form, by hand):
- The map x -> c + M(p) (x - c) (c = (0.3, -0.2)) with M = diag(1/2, 1/2) and an impact that
  ends in an entry for p < 0, M = diag(2, 1/2) and the impact a rebound for p >= 0: the orbit
  c is stable below 0 and unstable above (a multiplier 2), and its impact sequence changes at
  p = 0 (one impact, another outcome: an impact-sequence change), as Case 2's at xi = 0.37687
  (test_continuation).
- ``_near``: "to 1e3 locate_tol, relative above 1". With locate_tol = 1e-8 at a = 1500 (a
  parameter in large units) the tolerance is 1e-5 (1 + 1500) = 1.5e-2: 1500 and 1500.005 are
  one, 1500 and 1500.02 two. At a = 0.5 it is 1.5e-5: 1.4995e-5 apart one, 1.5005e-5 two.
- A switched branch (follow with a ``parent``) ends where it rejoins its parent: at a fold of
  its own map that is a period-doubling of the parent. Built for it: the map followed,
  y -> y + p + y^2, z -> z / 2 (period 2), has the orbits y = -+sqrt(-p) for p < 0 (multiplier
  1 + 2 y) and a fold at p = 0, y = 0, where the parameter turns back; the parent (period 1),
  y -> -(1 + p) y, z -> z / 2, has there the orbit 0 with the multiplier -(1 + p) = -1: a
  period-doubling at p = 0. A parent whose orbit there has the multiplier -1/2 is no doubling:
  the fold is then a fold and the branch turns back. As a ``GearMap`` the parent takes p None
  for its base value (here p = 0.3, multiplier -1.3).
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.analysis.bifurcations import Bifurcation
from geardyn.analysis.continuation import ContinuationSettings, _near, _on, follow
from geardyn.analysis.orbits import MapPoint
from geardyn.dynamics.codes import ImpactKind, Outcome, Status

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

CENTRE = np.array([0.3, -0.2])
SURFACE = int(ImpactKind.SURFACE_BOUNDARY)
#: The first step of the branches followed here.
STEP = ContinuationSettings(step=0.01)


class _Sequence:
    """The orbit c, stable with an entry for p < 0, unstable (multiplier 2) with a rebound for p >= 0."""

    period = 1

    def __call__(self, x, p) -> MapPoint:
        m, outcome = (np.diag([2.0, 0.5]), Outcome.REBOUND) if p >= 0.0 else (0.5 * np.eye(2), Outcome.ENTER)
        log = np.array([[0.5, SURFACE, -0.4, 1.0, int(outcome)]])       # (time, kind, velocity, force, outcome)
        return MapPoint(CENTRE + m @ (np.asarray(x, dtype=float) - CENTRE), m, Status.OK, log)


def test_a_change_of_the_impact_sequence_says_the_stability_on_both_sides():
    branch = follow(_Sequence(), "p", -0.2, 0.3, CENTRE + 0.1, STEP)
    (change,) = branch.bifurcations
    assert change.kind == "impact-sequence change" and change.value == pytest.approx(0.0, abs=1e-8)
    assert change.stable_before is True and change.stable_after is False
    assert branch.stable[branch.values < 0.0].all() and not branch.stable[branch.values > 0.0].any()
    assert change.record()["stable_after"] is False


def test_located_values_are_one_to_1e3_locate_tol_relative_above_1():
    assert _near(1500.0, 1500.005, 1e-8) and _near(1500.005, 1500.0, 1e-8)
    assert not _near(1500.0, 1500.02, 1e-8)
    assert _near(0.5, 0.5 + 1.4995e-5, 1e-8)
    assert not _near(0.5, 0.5 + 1.5005e-5, 1e-8)


class _Fold:
    """y -> y + p + y^2, z -> z / 2, as a period-2 map: a fold at p = 0, y = 0."""

    period = 2

    def __call__(self, x, p) -> MapPoint:
        y, z = map(float, x)
        return MapPoint(np.array([y + p + y * y, 0.5 * z]), np.diag([1.0 + 2.0 * y, 0.5]), Status.OK)


class _Parent:
    """y -> -(s + p) y, z -> z / 2 (period 1): a doubling at p = 1 - s; p None is the base value 0.3."""

    period = 1

    def __init__(self, s: float = 1.0):
        self.s = s

    def __call__(self, x, p=None) -> MapPoint:
        p = 0.3 if p is None else float(p)
        y, z = map(float, x)
        return MapPoint(np.array([-(self.s + p) * y, 0.5 * z]), np.diag([-(self.s + p), 0.5]), Status.OK)


def test_a_fold_on_the_parents_doubling_is_where_the_branch_rejoins_it():
    """From y = -0.5 at p = -0.25 up: the branch ends at its fold p = 0, y = 0, the parent's
    doubling, which it records as where it rejoins (not as a bifurcation of its own)."""
    branch = follow(_Fold(), "p", -0.25, 0.5, np.array([-0.5, 0.0]), STEP, (-0.5, 0.5), _Parent())
    assert branch.parent == 1 and branch.rejoins == pytest.approx(0.0, abs=1e-7)
    assert branch.end.startswith("rejoined the period-1 branch"), branch.end
    assert branch.bifurcations == []
    assert branch.values[-1] == branch.rejoins and np.all(np.diff(branch.values) > 0.0)
    np.testing.assert_allclose(branch.points[-1], [0.0, 0.0], atol=1e-4)
    np.testing.assert_allclose(branch.points[:, 0], -np.sqrt(-branch.values), atol=1e-4)
    assert branch.multipliers.shape == (branch.values.size, 2)
    # the last multipliers are those of the step that crossed the fold, within one step (<= 0.05 of the
    # range 0.75) of it: 1 + 2 y with |y| <= 0.0375, and 1/2
    assert np.all(np.isfinite(branch.multipliers))
    np.testing.assert_allclose(branch.multipliers[-1].real, [1.0, 0.5], atol=0.08)
    assert branch.record()["rejoins"] == branch.rejoins


def test_a_fold_elsewhere_than_the_parents_doubling_is_a_fold():
    """The parent with the multiplier -1/2 at the fold: no doubling there; the fold is located
    and the branch turns back onto y = +sqrt(-p)."""
    branch = follow(_Fold(), "p", -0.25, 0.5, np.array([-0.5, 0.0]), STEP, (-0.5, 0.5), _Parent(0.5))
    assert branch.rejoins is None and [b.kind for b in branch.bifurcations] == ["fold"]
    assert branch.bifurcations[0].value == pytest.approx(0.0, abs=1e-7)
    assert branch.points[-1, 0] > 0.1 and branch.values[-1] < 0.0


def test_on_shoots_the_parent_at_the_folds_value():
    """The parent's doubling is at p = 0 (multiplier -1), not at its base value 0.3 (-1.3)."""
    at_doubling = Bifurcation(0.0, "fold", 2, (1e-6, 0.0))
    assert _on(_Parent(), at_doubling, 1e-10)
    assert not _on(_Parent(), Bifurcation(0.3, "fold", 2, (1e-6, 0.0)), 1e-10)
    assert not _on(_Parent(0.5), at_doubling, 1e-10)
