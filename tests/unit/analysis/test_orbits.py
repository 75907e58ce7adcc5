"""Periodic orbits by Newton shooting with the exact monodromy matrix (geardyn.analysis.orbits,
issue 13).

References:
- The damped linear oscillator x'' + xi x' + x = F + D + eps w^2 cos(w t) (the impact model in
  permanent tooth surface contact with a constant stiffness, no friction, no pulses, uniform
  damping): its periodic orbit is x = D + F + Re(X e^(i w t)), X = eps w^2 / (1 - w^2 + i xi w),
  and its Floquet multipliers over T = 2 pi / w are exp(lambda T), lambda = -xi/2 +- i sqrt(1 - xi^2/4).
- The monodromy matrix of an impacting orbit against central finite differences of the
  stroboscopic map (the same kernel run without its tangent).
- Consistency with the Lyapunov code: on a stable k-periodic orbit, ln |mu_max| / (k T) is the
  top Lyapunov exponent of the tangent carried along the orbit (Mueller 1995).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from geardyn.analysis.lyapunov import lyapunov_spectrum
from geardyn.analysis.orbits import periodic_orbit, stroboscopic_map
from geardyn.dynamics.models import ImpactModel, MeshExcitation, StiffnessModel
from geardyn.dynamics.readings import ARGUED
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

LINEAR = ImpactModel(MeshExcitation(stiffness=StiffnessModel.SQUARE, stiffness_ratio=1.0, friction=False),
                     switching=False, damping_rule="uniform")


@pytest.mark.parametrize("xi, omega", [(0.3, 1.2), (0.05, 0.7), (1.0, 2.0)])
def test_the_linear_oscillator_orbit_and_its_multipliers(xi, omega):
    p = DimensionlessParameters(load=5.0, omega=omega, damping=xi, error=0.12)
    orbit = periodic_orbit(LINEAR, p, x0=(6.0, 0.0))
    assert orbit.converged and orbit.stable and orbit.period == 1
    x_forced = p.error * omega**2 / (1 - omega**2 + 1j * xi * omega)
    assert orbit.point == pytest.approx((p.backlash + p.load + x_forced.real, -omega * x_forced.imag), abs=1e-9)
    lam = complex(-xi / 2, math.sqrt(1 - xi**2 / 4))
    expected = sorted([np.exp(lam * p.period), np.exp(lam.conjugate() * p.period)], key=lambda z: z.imag)
    got = sorted(orbit.multipliers, key=lambda z: z.imag)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-8)
    assert orbit.record()["multipliers"] == [[float(m.real), float(m.imag)] for m in orbit.multipliers]


def test_the_monodromy_of_an_impacting_orbit_is_the_derivative_of_the_map():
    """Case 2 with the force law: a period-1 orbit with boundary impacts and entries every
    period; M against central differences (h = 1e-6) of P(x), to 1e-5."""
    model = ARGUED.models(table1_pair())["impact"]
    p = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
    orbit = periodic_orbit(model, p)
    assert orbit.converged and orbit.stable
    h = 1e-6
    numeric = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        plus, _, _ = stroboscopic_map(model, p, np.array(orbit.point) + e)
        minus, _, _ = stroboscopic_map(model, p, np.array(orbit.point) - e)
        numeric[:, j] = (plus - minus) / (2 * h)
    np.testing.assert_allclose(orbit.monodromy, numeric, rtol=0, atol=1e-5)


def test_the_multipliers_are_the_lyapunov_exponents_of_the_orbit():
    """Along the orbit the two exponents sum to ln |det M| / T for any number of periods (the
    QR's R diagonal multiplies to det M), and lambda1 tends to ln |mu_max| / T as 1 / n
    (multipliers -0.711 and -0.032, measured: 8e-4 relative after 500 periods)."""
    model = ARGUED.models(table1_pair())["impact"]
    p = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
    orbit = periodic_orbit(model, p)
    l1, l2, _ = lyapunov_spectrum(model, p, periods=500, transient=0, x0=orbit.point)
    assert (l1 + l2) * p.period == pytest.approx(math.log(abs(np.prod(orbit.multipliers))), rel=1e-9)
    assert l1 == pytest.approx(math.log(abs(orbit.multipliers[0])) / p.period, rel=2e-3)


def test_newton_finds_the_impacting_orbit_from_a_perturbed_start():
    model = ARGUED.models(table1_pair())["impact"]
    p = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, restitution=0.555)
    orbit = periodic_orbit(model, p)
    start = (orbit.point[0] + 0.01, orbit.point[1] - 0.01)
    again = periodic_orbit(model, p, x0=start)
    assert again.converged and again.iterations >= 2
    assert again.point == pytest.approx(orbit.point, abs=1e-9)


def test_shooting_refuses_what_it_cannot_do():
    from geardyn.physics.errors import InvalidParameter

    p = DimensionlessParameters(load=5.0, omega=1.2, damping=0.3, error=0.12)
    for kwargs, field in (({"period": 0}, "period"), ({"x0": (math.nan, 0.0)}, "x0"),
                          ({"max_iterations": 0}, "max_iterations")):
        with pytest.raises(InvalidParameter) as info:
            periodic_orbit(LINEAR, p, **kwargs)
        assert info.value.field.startswith(field)
