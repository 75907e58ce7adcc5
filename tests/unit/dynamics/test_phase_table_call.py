"""The kernel's phase table read at any phase (geardyn.dynamics.tables.PhaseTable.__call__).

Reference: every column is a periodic function of the mesh phase (period 1), so the table
at phase + n, n any integer, is the table at phase; its column ``cos`` is cos(2 pi phase)
exactly (to 3e-15, test_tables), so at the phases 1.25, 2.6, -0.25 and -1.9 it reads
cos(pi / 2) = 0, cos(1.2 pi), cos(-pi / 2) = 0 and cos(-3.8 pi) = cos(0.2 pi).
"""

from __future__ import annotations

import numpy as np

from geardyn.dynamics.models import ImpactModel, MeshExcitation, phase_table
from geardyn.dynamics.tables import COLUMNS


def test_the_table_is_periodic_in_the_phase():
    table = phase_table(ImpactModel(MeshExcitation(friction=False)))
    phase = np.array([1.25, 2.6, -0.25, -1.9])
    inside = np.array([0.25, 0.6, 0.75, 0.1])
    np.testing.assert_allclose(table(phase)[COLUMNS.index("cos")], np.cos(2 * np.pi * phase), rtol=0, atol=1e-13)
    np.testing.assert_allclose(table(phase), table(inside), rtol=1e-12, atol=1e-14)
