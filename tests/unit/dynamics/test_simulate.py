"""``simulate`` against closed forms (issue 10): the tooth pairs of every sample, and the
time and velocity of boundary impacts located by the kernel.

References:
- Mesh phase of a sample: tau / (2 pi / omega) mod 1; 2 pairs in the double-tooth zone
  [0, eps_alpha - 1), 1 in the single-tooth zone, 0 when disengaged
  (geardyn.physics.meshing.MeshGeometry.classify, paper 2.1).
- Free flight in the backlash with damping (readings.ARGUED, damping in the backlash as by
  default before issue 23; docs/model.md 7.2-7.3):
  x'' + xi x' = F + eps omega^2 cos(omega tau), a linear ODE with the closed form
  x = C1 + C2 exp(-xi tau) + (F / xi) tau + A cos(omega tau) + B sin(omega tau),
  A = -eps omega^2 / (omega^2 + xi^2), B = xi eps omega / (omega^2 + xi^2); after a rebound
  at x = D the flight starts from (D, -e v) (Newton's restitution law).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from geardyn.dynamics import _kernels as K
from geardyn.dynamics.models import MeshExcitation, StiffnessModel
from geardyn.dynamics.codes import Contact, Status
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.meshing import MeshGeometry

from geardyn.dynamics.readings import ARGUED
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

#: The force law and shared damping (``readings.ARGUED``) that these tests were written on.
ARGUED_IMPACT = ARGUED.models(table1_pair())["impact"]

CASE2 = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, backlash=1.0, restitution=0.555)
SECTION_45 = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0, restitution=0.555)


def test_every_sample_has_the_tooth_pairs_of_its_phase():
    model = ARGUED_IMPACT
    p = SECTION_45
    tr = simulate(model, p, periods=60, transient=100)
    assert tr.status is Status.OK
    geom = MeshGeometry(model.excitation.pair)
    clear = np.abs(np.abs(tr.x) - p.backlash) > 1e-9        # the mode is x's side of +-D off the boundary
    expected = np.array([geom.classify(x, t / p.period, p.backlash).pairs for x, t in zip(tr.x[clear], tr.time[clear])])
    np.testing.assert_array_equal(tr.pairs[clear], expected)
    assert set(np.unique(tr.pairs[clear])) == {0, 1, 2}       # all three occur in this run
    assert set(np.unique(tr.contact)) >= {Contact.DISENGAGED, Contact.SURFACE}


def _flight(t0: float, x0: float, v0: float, p: DimensionlessParameters):
    """x(tau), v(tau) of the damped free flight from (x0, v0) at t0 (closed form)."""
    w, c, a = p.omega, p.damping, p.error * p.omega**2
    amp_a, amp_b = -a / (w * w + c * c), c * a / (w * (w * w + c * c))

    def particular(t):
        return (p.load / c) * t + amp_a * math.cos(w * t) + amp_b * math.sin(w * t)

    def particular_v(t):
        return p.load / c - amp_a * w * math.sin(w * t) + amp_b * w * math.cos(w * t)

    c2 = -(v0 - particular_v(t0)) / c * math.exp(c * t0)          # v = -c C2 exp(-c t) + x_p'
    c1 = x0 - c2 * math.exp(-c * t0) - particular(t0)
    return (lambda t: c1 + c2 * math.exp(-c * t) + particular(t),
            lambda t: -c * c2 * math.exp(-c * t) + particular_v(t))


def test_boundary_impacts_are_located_to_round_off():
    """Every flight that follows a rebound at x = D ends where the closed form reaches +-D
    first; the kernel's impact time agrees to 2e-11 and the approach velocity to 5e-12
    (measured: 4.3e-12 and 7.9e-13 over 13 flights). The integrator's tolerance is tight
    (rtol 1e-13) so that the integration error of the flight stays below what is checked:
    what is left is the location of the crossing (Hermite interpolant, then Newton steps
    to round-off)."""
    model = dataclasses.replace(ARGUED_IMPACT, excitation=MeshExcitation(stiffness=StiffnessModel.SQUARE, friction=False),
                                switching=False)
    p = CASE2
    tr = simulate(model, p, periods=40, transient=0, integration=Integration(rtol=1e-13, atol=1e-15))
    assert tr.status is Status.OK
    imp = tr.impacts
    boundary = {K.SURFACE_BOUNDARY: p.backlash, K.BACK_BOUNDARY: -p.backlash}
    checked = 0
    for i in range(len(imp["time"]) - 1):
        if imp["kind"][i] != K.SURFACE_BOUNDARY or imp["outcome"][i] != K.REBOUND:
            continue
        t0, v_in = imp["time"][i], imp["velocity"][i]
        x, v = _flight(t0, p.backlash, -p.restitution * v_in, p)
        t1 = imp["time"][i + 1]
        target = boundary[int(imp["kind"][i + 1])]
        grid = np.linspace(t0 + 1e-9, t1 + 1e-3, 4000)
        gap = np.array([x(t) - target for t in grid])
        first = int(np.flatnonzero(np.sign(gap[1:]) != np.sign(gap[:-1]))[0])
        root = brentq(lambda t: x(t) - target, grid[first], grid[first + 1], xtol=1e-15, rtol=1e-15)
        assert t1 == pytest.approx(root, abs=2e-11), (i, t1 - root)
        assert imp["velocity"][i + 1] == pytest.approx(abs(v(root)), abs=5e-12), i
        checked += 1
    assert checked >= 3, "no rebound followed by a flight: choose parameters with chattering"


@pytest.mark.parametrize("offset", [-3e-3, -1e-4, 2e-3])
def test_newton_polishing_reaches_the_closed_form_crossing(offset):
    """The kernel's crossing polisher started off the crossing by ``offset`` (before or
    after it) on the closed-form free flight ends on the crossing time to 1e-12 and its
    velocity to 1e-12: Newton's method converges quadratically, so its few steps bring a
    guess 3e-3 off to round-off, where one step would leave an error of about
    a offset^2 / (2 v^2) ~ 1e-6 (issue 10: the polisher cut to one step)."""
    p = CASE2
    model = dataclasses.replace(ARGUED_IMPACT, excitation=MeshExcitation(stiffness=StiffnessModel.SQUARE, friction=False),
                                switching=False)
    args = model.kernel_arguments(p)
    x, v = _flight(0.0, 0.0, 0.5, p)
    root = brentq(lambda t: x(t) - p.backlash, 0.0, 2.5, xtol=1e-15, rtol=1e-15)
    guess = root + offset
    counts = np.zeros(6, dtype=np.int64)
    seg = K._segment(args.numbers, args.table, args.pulses, np.zeros(0, dtype=np.bool_), args.events, 0, 0.0, p.period)
    t, v_end = K._polish_crossing(guess, x(guess), v(guess), p.backlash, K.DISENGAGED, seg, counts)
    assert t == pytest.approx(root, abs=1e-12)
    assert v_end == pytest.approx(v(root), abs=1e-12)
    assert counts[K.C_EVALS] >= 8                # at least two Newton steps were needed
