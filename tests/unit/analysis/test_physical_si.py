"""SI results of every value of a sweep (geardyn.analysis.physical.sweep_si, issue 14).

Reference (by hand, from the scales of the module docstring: length b_c, force k_m b_c,
dynamic factor = largest mesh force / static load F): at an operating point of
``half_backlash_m`` 50e-6 (50 um per unit of x) and ``force_unit_N`` 1.8e4, rows with
x_mean 1.5 and 3.0 and force_max 1.0 and 3.0 give a mean DTE of 75 and 150 um and a
largest mesh force of 18 000 and 54 000 N. In a sweep of the load (F 0.5 and 2.0) the
dynamic factors are 1.0 / 0.5 = 2 and 3.0 / 2.0 = 1.5; in a sweep of omega at the base's
F = 2.0 they are 0.5 and 1.5.
"""

from __future__ import annotations

import numpy as np

from geardyn.analysis.physical import sweep_si
from geardyn.analysis.summary import RESPONSE_FIELDS
from geardyn.analysis.sweep import SweepResult
from geardyn.parameters.dimensionless import DimensionlessParameters, Scales
from geardyn.parameters.operating_point import AtOperatingPoint, OperatingPointSI

BASE = DimensionlessParameters(load=2.0, omega=1.2, damping=0.15, error=0.2)
#: k_m 3.6e8 N/m over b_c 50 um: a force unit of 1.8e4 N.
OPERATING = AtOperatingPoint(OperatingPointSI(speed_rpm=1000.0, backlash_um=100.0, power_W=1.0), BASE,
                             Scales(half_backlash=50e-6, mean_stiffness=3.6e8, mass=1e-3))


def _result(vary: str, values) -> SweepResult:
    n = len(values)
    response = np.zeros((n, len(RESPONSE_FIELDS)))
    response[:, RESPONSE_FIELDS.index("x_mean")] = [1.5, 3.0]
    response[:, RESPONSE_FIELDS.index("force_max")] = [1.0, 3.0]
    return SweepResult(vary=vary, values=np.asarray(values, dtype=float), poincare=np.zeros((n, 1, 2)),
                       period=np.ones(n, dtype=np.int64), tle=np.full(n, np.nan), status=np.zeros(n, dtype=np.int64),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, np.nan),
                       state_fractions=np.zeros((n, 3)), response=response, direction="fixed")


def test_a_load_sweep_in_si():
    si = sweep_si(_result("load", [0.5, 2.0]), BASE, OPERATING)
    np.testing.assert_allclose(si["dte_mean_um"], [75.0, 150.0], rtol=1e-12)
    np.testing.assert_allclose(si["mesh_force_max_N"], [18000.0, 54000.0], rtol=1e-12)
    np.testing.assert_allclose(si["dynamic_factor"], [2.0, 1.5], rtol=1e-12)


def test_a_speed_sweep_takes_the_load_of_its_base():
    si = sweep_si(_result("omega", [1.0, 1.4]), BASE, OPERATING)
    np.testing.assert_allclose(si["dte_mean_um"], [75.0, 150.0], rtol=1e-12)
    np.testing.assert_allclose(si["dynamic_factor"], [0.5, 1.5], rtol=1e-12)
