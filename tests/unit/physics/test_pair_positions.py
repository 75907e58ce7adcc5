"""``MeshGeometry.pair_positions`` in double precision whatever the phases' dtype: phases
stored as float32 (or float16) are exact in float64, and the positions (m) are
Mi + phase p_b and one base pitch more (paper 2.1), computed in float64."""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.parameters.paper import table1_pair
from geardyn.physics.meshing import MeshGeometry


@pytest.fixture(scope="module")
def geom():
    return MeshGeometry(table1_pair())


@pytest.mark.parametrize("dtype", [np.float32, np.float16])
def test_low_precision_phases_give_double_precision_positions(geom, dtype):
    phase = np.array([0.1, 0.3, 0.7], dtype=dtype)
    exact = phase.astype(np.float64)                        # widening is exact
    s_enter, s_leave = geom.pair_positions(phase)
    pb, mi = geom.pair.base_pitch, geom.positions["Mi"]
    assert s_enter.dtype == np.float64 and s_leave.dtype == np.float64
    np.testing.assert_allclose(s_enter, mi + exact * pb, rtol=1e-15)
    np.testing.assert_allclose(s_leave[:2], mi + (exact[:2] + 1.0) * pb, rtol=1e-15)
    assert np.isnan(s_leave[2])                             # 0.7 is past the double zone (0.595)
