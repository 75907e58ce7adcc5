"""Where a change of the response counts as a jump (geardyn.analysis.response.jumps, issue 14).

Reference (by hand, from the definition of ``JUMP_SHARE`` and ``JUMP_CONTRAST``: a jump is a
change of more than 0.1 of the curve's range and *more than* 3 times the changes on either
side of it): x_rms = 0, 0, 1, 4, 4 over omega 1.0 ... 1.4 has the changes 0, 1, 3, 0 and the
range 4. The change 3 (omega 1.2 -> 1.3) is three times its neighbour 1, not more: no jump.
With x_rms = 0, 0, 1, 4.5, 4.5 the change 3.5 is more than 3 times 1: a jump at 1.25,
from 1 to 4.5. (All these numbers are exact in binary.)
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.analysis.response import JUMP_CONTRAST, jumps
from geardyn.analysis.summary import RESPONSE_FIELDS
from geardyn.analysis.sweep import SweepResult

VALUES = [1.0, 1.1, 1.2, 1.3, 1.4]


def _result(x_rms) -> SweepResult:
    n = len(x_rms)
    response = np.zeros((n, len(RESPONSE_FIELDS)))
    response[:, RESPONSE_FIELDS.index("x_rms")] = x_rms
    return SweepResult(vary="omega", values=np.asarray(VALUES), poincare=np.zeros((n, 1, 2)),
                       period=np.ones(n, dtype=np.int64), tle=np.full(n, np.nan), status=np.zeros(n, dtype=np.int64),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, np.nan),
                       state_fractions=np.zeros((n, 3)), response=response, direction="up")


def test_a_change_just_three_times_its_neighbour_is_not_a_jump():
    assert JUMP_CONTRAST == 3.0
    assert jumps(_result([0.0, 0.0, 1.0, 4.0, 4.0])) == []


def test_a_change_more_than_three_times_its_neighbour_is_a_jump():
    (jump,) = jumps(_result([0.0, 0.0, 1.0, 4.5, 4.5]))
    assert jump == {"value": pytest.approx(1.25), "direction": "up", "before": 1.0, "after": 4.5}
