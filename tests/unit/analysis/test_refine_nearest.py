"""Which located bifurcation stands for a sweep transition when there are several in its grid
bracket (geardyn.analysis.refine.by_continuation, issue 24).

Reference (by hand, from the definition in the module's docstring: "inside its grid bracket,
the nearest where there are several"): a synthetic sweep at 0.25, 0.30, 0.37, 0.40 with
periods 1, 1, 2, 2 has one period-doubling transition, at the middle of its bracket
(0.30 + 0.37) / 2 = 0.335. With period-doublings located at 0.31 and 0.34 (both inside
[0.30, 0.37]; 0.025 and 0.005 from 0.335) the transition is the one at 0.34, whatever the
order in which the branches list them. A fold at 0.3352 (nearer, but not a kind that stands
for a period-doubling) and a period-doubling at 0.38 (nearer than 0.31, outside the bracket)
are not taken.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.analysis.bifurcations import Bifurcation
from geardyn.analysis.continuation import Branch
from geardyn.analysis.refine import by_continuation
from geardyn.analysis.sweep import SweepResult, transitions

VALUES, PERIODS = [0.25, 0.30, 0.37, 0.40], [1, 1, 2, 2]


def _sweep() -> SweepResult:
    n = len(VALUES)
    return SweepResult(vary="damping", values=np.asarray(VALUES), poincare=np.zeros((n, 4, 2)),
                       period=np.asarray(PERIODS, dtype=np.int64), tle=np.full(n, math.nan),
                       status=np.zeros(n, dtype=np.int64), impacts_per_period=np.zeros(n),
                       double_zone_share=np.full(n, math.nan), state_fractions=np.zeros((n, 3)),
                       response=np.zeros((n, 6)), direction="fixed")


def _branch(period, bifurcations, parent=None, rejoins=None) -> Branch:
    """A stand-in continued branch with its located ``bifurcations`` (its points do not matter here)."""
    values = np.array([0.30, 0.37])
    return Branch("damping", period, values, np.zeros((2, 2)), np.zeros((2, 2), complex), np.ones(2, bool),
                  list(bifurcations), "range", parent=parent, rejoins=rejoins)


def _pd(value, period=1):
    return Bifurcation(value, "period-doubling", period, (0.0, 0.0))


def test_the_synthetic_sweep_has_one_doubling_at_0335():
    (t,) = transitions(_sweep())
    assert t["kind"] == "period-doubling" and t["value"] == pytest.approx(0.335, abs=1e-15)


@pytest.mark.parametrize("layout", ["two branches", "one branch", "a doubling and a rejoin"])
def test_the_nearest_of_two_doublings_in_the_bracket_stands_for_the_transition(layout):
    """Doublings at 0.31 and 0.34 in the bracket [0.30, 0.37] of the transition at 0.335:
    the one at 0.34 (0.005 away, not 0.025), the farther one always listed first."""
    distractors = _branch(1, [Bifurcation(0.3352, "fold", 1, (0.0, 0.0)), _pd(0.38)])
    branches = {"two branches": [_branch(1, [_pd(0.31)]), _branch(1, [_pd(0.34)])],
                "one branch": [_branch(1, [_pd(0.31), _pd(0.34)])],
                "a doubling and a rejoin": [_branch(1, [_pd(0.31)]), _branch(2, [], parent=1, rejoins=0.34)]}[layout]
    (t,) = transitions(_sweep())
    found = by_continuation(_sweep(), t, branches + [distractors])
    assert found is not None and found.kind == "period-doubling"
    assert found.value == pytest.approx(0.34, abs=1e-15), f"took {found.value}, not the nearest 0.34"
