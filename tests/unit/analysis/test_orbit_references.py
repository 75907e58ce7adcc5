"""Shooting and continuation against systems whose orbits and bifurcations are known
independently (issue 13).

References:
- The bouncing ball on a sinusoidally vibrating table, exact (not the high-bounce
  approximation): the impact model in the backlash with no damping, no pulses and the rebound
  law (the defaults before issue 23, readings.ISSUE12, whose boundary impacts take the
  parameters' restitution e) is y'' = -g - s''(t), y = D - x the height above the tooth
  surface, g = F, table s(t) = -A cos(w t) (A = eps), impacts y' -> -e y'. Its period-1
  orbit (one impact per period T = 2 pi / w) takes off at the phase w theta with
  sin(w theta) = sigma = g T (1 - e) / (2 A w (1 + e)) at the speed u = e g T / (1 + e); the
  impact map's Jacobian has det e^2 and trace 1 + e^2 + (1 + e)^2 s''(theta) / g (derived in
  docs/model.md 8, as in Holmes 1982 for the high-bounce map), so the Floquet multipliers are
  the roots of mu^2 - tr mu + e^2; the stable orbit (cos(w theta) < 0) is born at the fold
  A_sn = (g / w^2) pi (1 - e) / (1 + e) and doubles at
  A_pd = (g / w^2) sqrt((2 (1 + e^2) / (1 + e)^2)^2 + (pi (1 - e) / (1 + e))^2).
- The forced double-well Duffing oscillator x'' + 0.3 x' - x + x^3 = gamma cos(1.2 t)
  (Holmes 1979; Guckenheimer & Holmes 1983, section 2.2, Fig. 2.2.5: a period-1 attractor
  at gamma = 0.20 and a period-2 one at 0.28), through the generic continuation with a map of
  this test's own (scipy's DOP853 with the variational equations); the located
  period-doubling is also bracketed by direct iteration of the map on both sides.
- The piecewise-linear clearance oscillator of Kahraman & Singh (1990) (the impact-free
  model with a constant stiffness and the damping in every state, the backlash included, as
  before issue 23) against an independent shooting code written here: scipy's solve_ivp
  piece by piece with events at x = +-D, Newton on P(x) - x with a finite-difference
  Jacobian; and its grazing: in permanent contact its orbit is linear and touches x = D at a
  load equal to the forced amplitude.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from geardyn.analysis.continuation import ContinuationSettings, continuation, follow
from geardyn.analysis.orbits import MapPoint, periodic_orbit
from geardyn.dynamics.codes import Status
from geardyn.dynamics.models import ImpactFreeModel, MeshExcitation, StiffnessModel
from geardyn.dynamics.readings import ISSUE12
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

G, W, E = 0.1, 1.2, 0.5
T = 2 * math.pi / W
#: The ball: the impact model of the defaults before issue 23 (``readings.ISSUE12``: the rebound law, the boundary
#: impacts at the parameters' restitution E, which the analytic orbit needs) without the switching pulses; measured
#: on it. (Since issue 23 the boundary restitution is 0.9 by default, whatever E.)
BALL = dataclasses.replace(ISSUE12, pulses="off").models(table1_pair())["impact"]
A_SN = G / W**2 * math.pi * (1 - E) / (1 + E)
A_PD = G / W**2 * math.sqrt((2 * (1 + E**2) / (1 + E) ** 2) ** 2 + (math.pi * (1 - E) / (1 + E)) ** 2)


def _ball(amplitude: float) -> DimensionlessParameters:
    return DimensionlessParameters(load=G, omega=W, damping=0.0, error=amplitude, restitution=E)


def _ball_point(amplitude: float) -> tuple[float, float]:
    """The period-1 orbit's state (x = 1 - y, x') at the section t = 0 mod T: free flight
    z'' = -g of the absolute height z = y + s from the take-off at the phase theta with
    y' = u to t = T."""
    sigma = G * T * (1 - E) / (2 * amplitude * W * (1 + E))
    theta, u = (math.pi - math.asin(sigma)) / W, E * G * T / (1 + E)
    table, table_speed = (lambda t: -amplitude * math.cos(W * t)), (lambda t: amplitude * W * math.sin(W * t))
    flight, speed = T - theta, u + table_speed(theta)
    y = table(theta) + speed * flight - G * flight**2 / 2 - table(T)
    return 1.0 - y, -(speed - G * flight - table_speed(T))


@pytest.mark.parametrize("amplitude", [0.08, 0.09, 0.1])
def test_the_bouncing_ball_orbit_and_multipliers_are_the_analytic_ones(amplitude):
    """Newton from a point 0.02 off the analytic orbit (the settled state is not used: at
    0.08 the start (0, 0) settles on a coexisting attractor that meshes)."""
    p = _ball(amplitude)
    exact = _ball_point(amplitude)
    orbit = periodic_orbit(BALL, p, x0=(exact[0] + 0.02, exact[1] - 0.02))
    assert orbit.converged and orbit.stable
    np.testing.assert_allclose(orbit.point, exact, rtol=0, atol=1e-9)
    sigma = G * T * (1 - E) / (2 * amplitude * W * (1 + E))
    trace = 1 + E**2 - (1 + E) ** 2 * amplitude * W**2 * math.sqrt(1 - sigma**2) / G
    expected = np.roots([1.0, -trace, E**2])
    np.testing.assert_allclose(sorted(orbit.multipliers, key=lambda z: (z.real, z.imag)),
                               sorted(expected, key=lambda z: (z.real, z.imag)), rtol=0, atol=1e-8)
    tr = simulate(BALL, p, periods=3, transient=0, x0=orbit.point, integration=Integration(rtol=1e-11, atol=1e-13))
    speeds, times = np.abs(tr.impacts["velocity"]), tr.impacts["time"]
    assert speeds.size == 3
    np.testing.assert_allclose(speeds, G * T / (1 + E), rtol=1e-8)
    np.testing.assert_allclose(np.mod(times, T), (math.pi - math.asin(sigma)) / W, rtol=0, atol=1e-8)


def test_the_bouncing_ball_doubles_and_folds_at_the_analytic_amplitudes():
    up = continuation(BALL, _ball(0.09), "error", 0.09, 0.12)
    assert [b.kind for b in up.bifurcations] == ["period-doubling"]
    assert up.bifurcations[0].value == pytest.approx(A_PD, abs=1e-8)
    down = continuation(BALL, _ball(0.09), "error", 0.09, 0.06)
    assert [b.kind for b in down.bifurcations] == ["fold"]
    assert down.bifurcations[0].value == pytest.approx(A_SN, abs=1e-8)
    assert down.stable[0] and not down.stable[-1]           # back on the unstable orbit after the fold


class _Duffing:
    """P(x) of x'' + 0.3 x' - x + x^3 = gamma cos(1.2 t) over one period, with its Jacobian."""

    period = 1

    def __call__(self, x: np.ndarray, gamma: float) -> MapPoint:
        def rhs(t, y):
            pos, vel, a, b, c, d = y
            k = -1.0 + 3.0 * pos**2
            return [vel, -0.3 * vel + pos - pos**3 + gamma * math.cos(1.2 * t), b, -k * a - 0.3 * b, d, -k * c - 0.3 * d]

        y = solve_ivp(rhs, (0.0, 2 * math.pi / 1.2), [x[0], x[1], 1.0, 0.0, 0.0, 1.0], method="DOP853",
                      rtol=1e-11, atol=1e-12).y[:, -1]
        return MapPoint(y[:2].copy(), np.array([[y[2], y[4]], [y[3], y[5]]]), Status.OK)


def test_the_duffing_period_doubling_lies_where_the_published_attractors_change():
    duffing = _Duffing()
    x = np.array([1.0, 0.0])
    for _ in range(150):
        x = duffing(x, 0.2).image
    branch = follow(duffing, "gamma", 0.2, 0.28, x, ContinuationSettings(step=0.004, locate_tol=1e-7))
    (pd,) = [b for b in branch.bifurcations if b.kind == "period-doubling"]
    assert 0.20 < pd.value < 0.28
    for gamma, period in ((pd.value - 2e-3, 1), (pd.value + 2e-3, 2)):
        y = np.array(pd.point)
        for _ in range(400):
            y = duffing(y, gamma).image
        orbit = [y]
        for _ in range(2):
            orbit.append(duffing(orbit[-1], gamma).image)
        assert np.linalg.norm(orbit[period] - orbit[0]) < 1e-6
        assert period == 1 or np.linalg.norm(orbit[1] - orbit[0]) > 1e-3


#: Kahraman & Singh's oscillator: the damping xi x' acts in every state, in the backlash as well (as in the
#: independent code below and the impact-free model before issue 23, on which this was measured).
CLEARANCE = ImpactFreeModel(MeshExcitation(stiffness=StiffnessModel.SQUARE, stiffness_ratio=1.0, friction=False),
                            damping_in_backlash=True)
CLEAR = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2)


def _clearance_map(x: np.ndarray, p: DimensionlessParameters) -> np.ndarray:
    """P(x) of x'' + xi x' + f(x) = F + eps w^2 cos(w t), f the dead zone of half-width D,
    integrated piece by piece between the crossings of x = +-D."""
    d = p.backlash

    def rhs(t, y):
        pos, vel = y
        f = pos - d if pos > d else (pos + d if pos < -d else 0.0)
        return [vel, p.load + p.error * p.omega**2 * math.cos(p.omega * t) - p.damping * vel - f]

    events = [lambda t, y, s=s: y[0] - s * d for s in (1.0, -1.0)]
    for ev in events:
        ev.terminal = True
    t, y, end = 0.0, np.array(x, dtype=float), p.period
    while t < end:
        sol = solve_ivp(rhs, (t, end), y, method="DOP853", rtol=1e-12, atol=1e-13, events=events)
        t, y = sol.t[-1], sol.y[:, -1]
        if sol.status == 1:                       # a crossing: step just past it
            t_next = min(t + 1e-12, end)
            y = y + (t_next - t) * np.array(rhs(t, y))
            t = t_next
    return y


def test_the_clearance_oscillator_orbit_matches_an_independent_shooting_code():
    x = np.array(periodic_orbit(CLEARANCE, CLEAR).point) + 0.01
    for _ in range(20):
        r = _clearance_map(x, CLEAR) - x
        h = 1e-6
        jac = np.column_stack([(_clearance_map(x + h * e, CLEAR) - _clearance_map(x - h * e, CLEAR)) / (2 * h)
                               for e in np.eye(2)])
        x = x - np.linalg.solve(jac - np.eye(2), r)
        if np.linalg.norm(r) < 1e-11:
            break
    ours = periodic_orbit(CLEARANCE, CLEAR)
    assert ours.converged
    y = simulate(CLEARANCE, CLEAR, periods=1, transient=0, x0=ours.point).x
    assert y.min() < CLEAR.backlash < y.max()               # the orbit leaves contact every period
    np.testing.assert_allclose(ours.point, x, rtol=0, atol=1e-8)
    np.testing.assert_allclose(ours.monodromy, jac, rtol=0, atol=1e-5)


def test_the_clearance_oscillator_grazes_where_its_linear_orbit_touches_the_backlash():
    """In permanent contact the constant-stiffness oscillator's orbit is
    x = D + F + Re(X e^(i w t)), |X| = eps w^2 / |1 - w^2 + i xi w|: its minimum touches
    x = D at F = |X|, where the teeth start to separate once per period (two kinks). The
    continuation in F locates the grazing there; to 2e-7 rather than 1e-8, because the
    integrator sees a crossing only once a step ends beyond x = D (a dip of depth dF lasts
    about sqrt(8 dF / (|X| w^2)), below one step for dF < 1e-7)."""
    p = DimensionlessParameters(load=2.0, omega=1.2, damping=0.15, error=0.2)
    branch = continuation(CLEARANCE, p, "load", 2.0, 0.5)
    (grazing,) = branch.bifurcations
    amplitude = p.error * p.omega**2 / abs(1 - p.omega**2 + 1j * p.damping * p.omega)
    assert grazing.kind == "grazing" and grazing.value == pytest.approx(amplitude, abs=2e-7)
    assert grazing.value < amplitude                    # a crossing is seen only past the touch
    assert branch.stable.all()
