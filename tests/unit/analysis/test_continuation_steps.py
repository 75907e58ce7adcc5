"""The steps of a continuation: the corrector's convergence test, a map that refuses a
parameter outside its range, and a counted pass (geardyn.analysis.continuation: _Problem.correct,
_Problem.evaluate, follow).

References (closed form, by hand):
- The contraction x -> c + (x - c) / 2 (c = (0.3, -0.2), both multipliers 1/2) has the fixed
  point c at every p: G(x, p) = (c - x) / 2, linear, so one Newton step from any guess lands
  on c exactly. A guess 2e-8 from c has |G| = 1e-8, above the corrector's tolerance
  tol (1 + |x|) = 1e-10 (1 + 0.36) = 1.4e-10: it is not yet an orbit and must be corrected,
  whatever the size of the parameter (at p = 1e6, a parameter in large units, tol times
  1 + |(x, p)| would be 1e-4, and the guess would pass as converged).
- A map that refuses p < 0 (it raises InvalidParameter, as a model outside its parameter
  range): a branch followed from p = 0.2 down towards -0.1 has its orbit c down to p = 0 and
  none below, so it ends there ("no orbit found beyond it") with every point at p >= 0.
- The same contraction about c for p < 0 and about c + (1, 0) for p >= 0 (a jump of the
  orbit at p = 0: a non-smooth point). Started at p = -1e-7 with a first step of 1e-5 of the
  range (below ``PASS_BELOW`` = 1e-4 of it), the first step lands 1 away from its prediction,
  so the branch passes: its first trial 1e-6 of the range on (p = 9e-7) is beyond the jump,
  where Newton finds c + (1, 0). That is the one non-smooth point of the map: ``passes`` is 1.
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.analysis.continuation import (
    PASS_BELOW,
    ContinuationSettings,
    _Problem,
    follow,
)
from geardyn.analysis.orbits import MapPoint
from geardyn.dynamics.codes import Status
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

CENTRE = np.array([0.3, -0.2])


class _Contraction:
    """x -> c + (x - c) / 2 at every p (p < 0 refused when ``refuse_negative``)."""

    period = 1

    def __init__(self, refuse_negative: bool = False):
        self.refuse_negative = refuse_negative

    def __call__(self, x, p) -> MapPoint:
        if self.refuse_negative and not p >= 0.0:
            raise InvalidParameter("p", f"must be >= 0, got {p!r}")
        x = np.asarray(x, dtype=float)
        return MapPoint(CENTRE + 0.5 * (x - CENTRE), 0.5 * np.eye(2), Status.OK)


def test_a_guess_is_corrected_to_the_state_tolerance_whatever_the_size_of_the_parameter():
    """The guess 2e-8 from c at p = 1e6 (|G| = 1e-8 > 1.4e-10) is corrected onto c: the
    returned point is an orbit to tol (1 + |x|), the state alone setting the scale (as shoot's)."""
    tol = 1e-10
    problem = _Problem(_Contraction(), ContinuationSettings(tol=tol))
    guess = np.array([CENTRE[0] + 2e-8, CENTRE[1], 1e6])
    assert np.linalg.norm(problem.evaluate(guess)[0]) == pytest.approx(1e-8)
    u, point, ok, jac = problem.correct(guess, np.array([0.0, 0.0, 1.0]))
    assert ok
    residual = float(np.linalg.norm(point.image - u[:2]))
    assert residual <= tol * (1.0 + np.linalg.norm(u[:2]))
    np.testing.assert_allclose(u, [*CENTRE, 1e6], rtol=0, atol=1e-12)
    np.testing.assert_allclose(jac, [[-0.5, 0.0, 0.0], [0.0, -0.5, 0.0]], atol=1e-9)   # [M - I | dG/dp = 0]


def test_a_parameter_the_map_refuses_is_no_orbit_and_the_branch_ends_at_the_edge():
    """Outside the map's range G is NaN and the map point not ok (no exception); a branch run
    into the edge p = 0 ends there, all its points the orbit c at p >= 0."""
    fmap = _Contraction(refuse_negative=True)
    g, point = _Problem(fmap, ContinuationSettings()).evaluate(np.array([*CENTRE, -0.01]))
    assert np.all(np.isnan(g)) and not point.ok and point.status is None
    assert point.jacobian.shape == (2, 2) and np.all(np.isnan(point.jacobian))
    branch = follow(fmap, "p", 0.2, -0.1, CENTRE + 0.1, ContinuationSettings(step=0.01))
    assert "no orbit found beyond it" in branch.end.lower(), branch.end
    assert np.all(branch.values >= 0.0) and branch.values.min() < 1e-3
    np.testing.assert_allclose(branch.points, np.tile(CENTRE, (branch.values.size, 1)), atol=1e-12)


class _Jump:
    """The contraction about c for p < 0 and about c + (1, 0) for p >= 0."""

    period = 1

    def __call__(self, x, p) -> MapPoint:
        centre = CENTRE + (np.array([1.0, 0.0]) if p >= 0.0 else 0.0)
        return MapPoint(centre + 0.5 * (np.asarray(x, dtype=float) - centre), 0.5 * np.eye(2), Status.OK)


def test_one_jump_of_the_orbit_is_one_pass():
    """Started 1e-7 below the jump with a first step of 1e-5 of the range (< PASS_BELOW), the
    branch passes the jump once and runs on to the end of the range on c + (1, 0)."""
    step = 1e-5
    assert step < PASS_BELOW * 1.0
    branch = follow(_Jump(), "p", -1e-7, 1.0 - 1e-7, CENTRE, ContinuationSettings(step=step))
    assert branch.passes == 1
    assert branch.end.startswith("left"), branch.end
    below = branch.values < 0.0
    assert below.sum() == 1 and branch.values[1] == pytest.approx(9e-7, rel=1e-6)
    np.testing.assert_allclose(branch.points[~below], np.tile(CENTRE + [1.0, 0.0], ((~below).sum(), 1)), atol=1e-12)
    assert branch.bifurcations == [] and branch.stable.all()
