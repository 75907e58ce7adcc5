"""The boundary impacts per cycle among the transitions of a sweep (geardyn.analysis.sweep.transitions).

Reference (``transitions``, by hand): at an unchanged period p > 0 the boundary impacts of
one cycle are the impacts per period times p, on both sides of the change; a change of
their rounded count is reported as "boundary impacts per cycle" "n0 per p periods" ->
"n1 per p periods". A period-2 orbit with one impact per period has 2 impacts per cycle,
so two such values in a row are no change; 1.5 per period after it is 3 per cycle.
"""

from __future__ import annotations

import math

import numpy as np

from geardyn.analysis.sweep import SweepResult, transitions


def _period_two(impacts_per_period) -> SweepResult:
    n = len(impacts_per_period)
    return SweepResult(vary="omega", values=np.arange(1.0, n + 1.0), poincare=np.ones((n, 4, 2)),
                       period=np.full(n, 2, dtype=np.int64), tle=np.full(n, math.nan),
                       status=np.zeros(n, dtype=np.int64), impacts_per_period=np.asarray(impacts_per_period, float),
                       double_zone_share=np.full(n, math.nan), state_fractions=np.zeros((n, 3)),
                       response=np.zeros((n, 6)), direction="fixed")


def test_the_same_impacts_per_cycle_at_period_two_are_no_transition():
    assert transitions(_period_two([1.0, 1.0])) == []


def test_impacts_per_cycle_at_period_two_count_both_periods():
    assert transitions(_period_two([1.0, 1.0, 1.5])) == [
        {"value": 2.5, "kind": "boundary impacts per cycle", "from": "2 per 2 periods", "to": "3 per 2 periods"}]
