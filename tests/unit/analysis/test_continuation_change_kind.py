"""How a change of an orbit's impact signature is named (geardyn.analysis.bifurcations._change_kind,
issue 24).

References (closed form, by hand):
- At a grazing an impact appears tangentially: at the touch of x = +-D the approach speed
  |x'| is 0, so just past it the new impact's approach speed is near 0 beside the orbit's
  other impacts (``GRAZING_SPEED`` = 0.01 of the fastest). The constructed maps below have a
  rebound at x = +D with |v_in| = 0.5 on both sides; on one side a rebound at x = -D with
  |v_in| = 0.002 is added: 0.002 / 0.5 = 0.004 < 0.01, a grazing, whichever side is given first.
- The same added impact with |v_in| = 0.3 (0.3 / 0.5 = 0.6 >= 0.01) is a change of the
  impact count, not a grazing; a change of the kinks alone is a grazing; the same number of
  impacts in another sequence is an impact-sequence change.
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.analysis.bifurcations import GRAZING_SPEED, _change_kind
from geardyn.analysis.orbits import MapPoint
from geardyn.dynamics.codes import ImpactKind, Outcome, Status

SURFACE, BACK = int(ImpactKind.SURFACE_BOUNDARY), int(ImpactKind.BACK_BOUNDARY)
REBOUND, ENTER = int(Outcome.REBOUND), int(Outcome.ENTER)


def _point(impacts, kinks=0) -> MapPoint:
    """A map evaluation whose log holds the boundary impacts (kind, v_in, outcome), in order;
    log rows are (time, kind, velocity, force, outcome) as the kernel writes them."""
    log = np.array([[0.1 * (i + 1), kind, v, 1.0, outcome] for i, (kind, v, outcome) in enumerate(impacts)],
                   dtype=float).reshape(-1, 5)
    return MapPoint(np.zeros(2), np.eye(2), Status.OK, log, kinks)


ONE_IMPACT = [(SURFACE, -0.5, REBOUND)]
GRAZED = [(SURFACE, -0.5, REBOUND), (BACK, 0.002, REBOUND)]       # the new impact at 0.4 % of the fastest
STRUCK = [(SURFACE, -0.5, REBOUND), (BACK, 0.3, REBOUND)]         # the new impact at 60 % of the fastest


def test_the_constructed_signatures_are_what_the_references_say():
    """The added impact is read: two impacts against one, approach speeds |v_in|."""
    assert len(_point(GRAZED).signature[0]) == 2 and len(_point(ONE_IMPACT).signature[0]) == 1
    np.testing.assert_allclose(_point(GRAZED).approach, [0.5, 0.002])
    assert 0.002 < GRAZING_SPEED * 0.5 < 0.3


@pytest.mark.parametrize("first_has_more", [True, False])
def test_an_impact_added_at_near_zero_speed_is_a_grazing(first_has_more):
    """An impact added with approach speed 0.002 beside 0.5 (ratio 0.004 < 0.01) is a grazing,
    read from the speeds of the side that has the extra impact, whichever side comes first."""
    more, fewer = _point(GRAZED), _point(ONE_IMPACT)
    one, other = (more, fewer) if first_has_more else (fewer, more)
    assert _change_kind(one, other) == "grazing", "added impact at |v_in| 0.002 of 0.5 read from the wrong side"


@pytest.mark.parametrize("first_has_more", [True, False])
def test_an_impact_added_at_finite_speed_is_an_impact_count_change(first_has_more):
    """The same impact added at approach speed 0.3 (ratio 0.6) changes the impact count."""
    more, fewer = _point(STRUCK), _point(ONE_IMPACT)
    one, other = (more, fewer) if first_has_more else (fewer, more)
    assert _change_kind(one, other) == "impact-count change"


def test_kinks_alone_and_a_reordered_sequence():
    """A change of the kinks alone (the same impacts) is a grazing; the same number of impacts
    in another sequence (entry instead of rebound at +D) an impact-sequence change."""
    assert _change_kind(_point(ONE_IMPACT, kinks=0), _point(ONE_IMPACT, kinks=2)) == "grazing"
    assert _change_kind(_point(ONE_IMPACT), _point([(SURFACE, -0.5, ENTER)])) == "impact-sequence change"
