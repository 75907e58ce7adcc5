"""The phases of one mesh period (geardyn.physics.mesh_stiffness.uniform_phase), which the
mesh stiffness and the load sharing are sampled at: the range of ``samples`` it accepts.

Reference: the error it raises states the range, "must be an integer from 8 to 1000000"
(physics.errors.check_count); the upper end keeps a mistyped count from allocating huge
arrays in mesh_stiffness / load_sharing (``geardyn stiffness --samples``). At the largest
count the midpoints of the 10^6 intervals are (i + 1/2) 1e-6: first 5e-7, last 1 - 5e-7.
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.physics.errors import InvalidParameter
from geardyn.physics.mesh_stiffness import uniform_phase

LARGEST = 1_000_000


def test_the_largest_count_is_a_million_midpoints():
    phase = uniform_phase(LARGEST)
    assert phase.shape == (LARGEST,)
    assert phase[0] == pytest.approx(5e-7, rel=1e-12) and phase[-1] == pytest.approx(1.0 - 5e-7, rel=1e-12)
    np.testing.assert_allclose(np.diff(phase[:3]), 1e-6, rtol=1e-9)


@pytest.mark.parametrize("samples", [LARGEST + 1, 1_500_000, 1_771_561])
def test_a_count_above_a_million_is_refused_with_the_range(samples):
    with pytest.raises(InvalidParameter) as info:
        uniform_phase(samples)
    assert info.value.field == "samples"
    assert "from 8 to 1000000" in info.value.message and str(samples) in info.value.message
