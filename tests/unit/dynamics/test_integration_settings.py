"""``Integration``'s count settings end where their ranges say (``check_count``: the
maximum keeps a typo from asking for terabytes or days): the step budget at 1e10 steps,
the impact log at 1e7 rows (5 float64 each: 400 MB). One more is refused, naming the
setting."""

from __future__ import annotations

import pytest

from geardyn.dynamics.simulate import Integration
from geardyn.physics.errors import InvalidParameter


@pytest.mark.parametrize("field, high", [("max_steps", 10**10), ("samples_per_period", 10**4),
                                         ("log_capacity", 10**7), ("fixed_steps", 10**6)])
def test_one_above_the_highest_count_is_refused(field, high):
    assert getattr(Integration(**{field: high}), field) == high
    with pytest.raises(InvalidParameter) as info:
        Integration(**{field: high + 1})
    assert info.value.field == field
