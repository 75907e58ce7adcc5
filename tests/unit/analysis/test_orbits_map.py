"""The options of periodic_orbit and what an Orbit prints (geardyn.analysis.orbits, issue 13).

References:
- The damped linear oscillator of test_orbits (permanent contact, constant stiffness, no
  pulses, uniform damping): at xi 0.3, omega 1.2 its orbit is stable with the Floquet
  multipliers exp(lambda T), lambda = -xi/2 +- i sqrt(1 - xi^2/4), T = 2 pi / omega:
  modulus exp(-xi T / 2) = exp(-0.15 * 5.23599) = 0.45593 for both.
- physics.errors.check_count: a count outside [minimum, maximum] is refused with the
  option's name; periodic_orbit takes 1 to 10^3 Newton iterations and 0 to 10^6 settling
  periods.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from geardyn.analysis.orbits import periodic_orbit
from geardyn.dynamics.models import ImpactModel, MeshExcitation, StiffnessModel
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

LINEAR = ImpactModel(MeshExcitation(stiffness=StiffnessModel.SQUARE, stiffness_ratio=1.0, friction=False),
                     switching=False, damping_rule="uniform")
P = DimensionlessParameters(load=5.0, omega=1.2, damping=0.3, error=0.12)


@pytest.mark.parametrize("kwargs, field", [
    ({"max_iterations": 1001}, "max_iterations"),
    ({"settle": -1}, "settle"),
    ({"settle": 10**6 + 1}, "settle"),
])
def test_counts_out_of_range_are_refused_by_name(kwargs, field):
    with pytest.raises(InvalidParameter) as info:
        periodic_orbit(LINEAR, P, **kwargs)
    assert info.value.field == field


def test_the_most_iterations_are_accepted():
    orbit = periodic_orbit(LINEAR, P, x0=(6.0, 0.0), max_iterations=1000)
    assert orbit.converged


def test_an_orbit_prints_its_multipliers():
    orbit = periodic_orbit(LINEAR, P, x0=(6.0, 0.0))
    text = repr(orbit)
    assert text.startswith("Orbit(period 1, point (") and "stable, converged" in text and "unstable" not in text
    listed = re.search(r"multipliers \[(.*?)\]", text).group(1).split(", ")
    assert len(listed) == 2
    modulus = math.exp(-P.damping * (2 * math.pi / P.omega) / 2)
    assert [abs(complex(m)) for m in listed] == pytest.approx([modulus, modulus], rel=1e-3)   # 4 digits
    assert np.abs(orbit.multipliers) == pytest.approx([modulus, modulus], rel=1e-8)
