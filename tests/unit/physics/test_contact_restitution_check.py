"""check_restitution (geardyn.physics.contact), the check of a --restitution given by hand.

Contract: e in [1e-6, 1] (CONTACT_RANGES["restitution"]: from the calibration's search floor
to elastic) is returned as a float; anything else is an ``InvalidParameter`` whose field is
``restitution``, so that the command line names the option to fix.
"""

from __future__ import annotations

import math

import pytest

from geardyn.physics.contact import check_restitution
from geardyn.physics.errors import InvalidParameter


@pytest.mark.parametrize("e", [1e-6, 0.5, 1.0, 1])
def test_restitution_in_range_is_returned_as_a_float(e):
    value = check_restitution(e)
    assert type(value) is float and value == e


@pytest.mark.parametrize("e", [0.0, 1e-7, 1.0 + 1e-12, 1.5, -0.5, math.nan, math.inf, True, "0.5"])
def test_restitution_out_of_range_names_the_restitution(e):
    with pytest.raises(InvalidParameter) as info:
        check_restitution(e)
    assert info.value.field == "restitution"
    assert str(info.value).startswith("restitution: must be a number in [1e-06, 1]")
