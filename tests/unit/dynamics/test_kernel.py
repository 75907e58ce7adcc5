"""The numba integrator of the dimensionless gear models (geardyn.dynamics._kernels,
simulate, models).

References:
- The impact-free model x'' + xi x' + kbar(tau) f(x) = F + eps omega^2 cos(omega tau),
  f(x) = x - D / 0 / x + D: Kahraman & Singh 1990, J. Sound Vib. 142(1) 49-75 (docs/model.md,
  /work/shared/reference/sources.md "Dimensionless backlash model"); the paper's four
  cases of section 4.3 (src/geardyn/parameters/published.toml [cases]):
  Case 1 F 0.5 xi 0.05 eps 0.12; Case 2 F 0.08 xi 0.5 eps 0.12; Case 3 F 0.005 xi 0.3
  eps 0.12; Case 4 F 0.005 xi 0.9 eps 0.9; omega 1.2 and D 1 in all four; e the
  calibrated restitution before issue 23 (K mesh, 0.55499), on which they were measured.
- Independent reference: tests.reference.ivp.reference_poincare, scipy solve_ivp
  DOP853 at rtol 1e-11, atol 1e-13, restarted at every segment boundary and kink.
- Classical RK4 has global error O(h^4) on a smooth right-hand side (Hairer, Norsett &
  Wanner, Solving ODEs I, 2nd ed., 1993, section II.3), so halving h divides it by 16.
- The boundary impact rule of the impact model and the free flight x'' = F + eps omega^2
  cos(omega tau) in disengagement (without damping in the backlash):
  geardyn.dynamics.models (module docstring) and docs/model.md; the rebound / entry maps
  x' -> -e x' / x' -> e x' and the chatter stop (rebound slower than chatter_velocity
  sticks): geardyn.dynamics._kernels module docstring.
- Zeno chatter of a bouncing ball under a constant force: the rebound speeds form a
  geometric sequence of ratio e (e.g. Brogliato, Nonsmooth Mechanics, 3rd ed., 2016,
  section 1.3.2).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from geardyn.dynamics import _kernels as K
from geardyn.dynamics.models import (
    ImpactFreeModel,
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
    pair_functions,
    contact_stiffness,
)
from geardyn.dynamics.codes import BoundaryLaw, Contact, ImpactKind, Status
from geardyn.dynamics.integration import TOLERANCES
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import RANGES, DimensionlessParameters
from geardyn.physics.errors import InvalidParameter

from geardyn.dynamics.readings import ARGUED, ISSUE12
from geardyn.parameters.paper import table1_pair
from tests.reference.ivp import reference_poincare

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

#: The force law and shared damping (``readings.ARGUED``) that these tests were written on.
ARGUED_IMPACT = ARGUED.models(table1_pair())["impact"]
#: The defaults before issue 23 (``readings.ISSUE12``: the rebound law, per-pair damping, K mesh, the calibrated
#: boundary restitution, damping in the backlash), on which the tests of rebounds and chatter were measured.
ISSUE12_IMPACT = ISSUE12.models(table1_pair())["impact"]
#: The calibrated restitution of those defaults (K mesh, 0.55499), the default of the parameters before issue 23.
ISSUE12_RESTITUTION = ISSUE12.restitution(table1_pair())
#: The impact-free model before issue 23: the potential-energy stiffness, h = 1 and damping in the backlash too.
PRE23_IMPACT_FREE = ImpactFreeModel(MeshExcitation(stiffness=StiffnessModel.TVMS, friction=False), damping_in_backlash=True)

SURFACE_KIND = ImpactKind.SURFACE_BOUNDARY
BACK_KIND = ImpactKind.BACK_BOUNDARY
PULSE_KINDS = {ImpactKind.MESH_IN, ImpactKind.DOUBLE_TO_SINGLE, ImpactKind.SINGLE_TO_DOUBLE, ImpactKind.MESH_OUT}

CASE1 = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, backlash=1.0,
                               restitution=ISSUE12_RESTITUTION)
CASE2 = DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12, backlash=1.0,
                               restitution=ISSUE12_RESTITUTION)
CASE3 = DimensionlessParameters(load=0.005, omega=1.2, damping=0.3, error=0.12, backlash=1.0,
                               restitution=ISSUE12_RESTITUTION)
CASE4 = DimensionlessParameters(load=0.005, omega=1.2, damping=0.9, error=0.9, backlash=1.0,
                               restitution=ISSUE12_RESTITUTION)

SQUARE = MeshExcitation(stiffness=StiffnessModel.SQUARE, friction=False)
#: With damping in the backlash, as the impact-free model before issue 23 (the accuracy tests were measured on it).
IMPACT_FREE_SQUARE = ImpactFreeModel(SQUARE, damping_in_backlash=True)


# --------------------------------------------------------------------------- accuracy
def test_impact_free_square_wave_matches_solve_ivp():
    """Case 1, 150 periods from rest: kernel (RKF45 at rtol 1e-11, atol 1e-13) against
    solve_ivp DOP853 (rtol 1e-11). Measured: 4.4e-9 on the last 51 Poincare points (the
    period-1 steady state), 7.3e-9 over all 151; tolerance 1e-7 (margin 14). With damping
    in the backlash, as measured before issue 23 (the reference always applies xi x')."""
    periods = 150
    ref = reference_poincare(IMPACT_FREE_SQUARE, CASE1, periods)
    tr = simulate(IMPACT_FREE_SQUARE, CASE1, periods=50, transient=periods - 50,
                  integration=Integration(rtol=1e-11, atol=1e-13))
    assert tr.status is Status.OK
    # the run passes through both contact regions, so the kinks at x = D are exercised
    assert set(np.unique(tr.contact)) == {Contact.DISENGAGED, Contact.SURFACE}
    assert np.all(np.isfinite(tr.poincare))
    np.testing.assert_allclose(tr.sampled_poincare, ref[-51:], rtol=0, atol=1e-7)
    np.testing.assert_allclose(tr.poincare, ref, rtol=0, atol=1e-7)


def test_periodic_case_poincare_points_repeat():
    """Case 1 is period-1 (paper 4.3): after 200 transient periods the Poincare points
    repeat to 1e-9 (measured 7e-12 at rtol 1e-12; the transient decays by about 0.87
    per period, 4e-6 after 100 periods, so a broken kernel or too short a transient fails)."""
    tr = simulate(IMPACT_FREE_SQUARE, CASE1, periods=50, transient=200,
                  integration=Integration(rtol=1e-12, atol=1e-14))
    assert tr.status is Status.OK
    pts = tr.sampled_poincare
    assert np.all(np.isfinite(pts))
    np.testing.assert_allclose(pts, np.broadcast_to(pts[-1], pts.shape), rtol=0, atol=1e-9)
    assert np.all(tr.poincare_contact[tr.transient:] == tr.poincare_contact[-1])


@pytest.mark.parametrize("stiffness", [StiffnessModel.SQUARE, StiffnessModel.HARMONIC])
def test_fixed_step_rk4_has_order_four_in_one_contact_region(stiffness):
    """F = 5, xi = 0.5 from x0 = (6, 0): the trajectory stays in tooth-surface contact
    (checked on 1024 samples per period), so kbar is smooth on every segment and the
    kernel lands on the segment boundaries. Error of the Poincare points after 4 periods
    against fixed_steps = 6400 (whose own error is about e_400 / 16^4). Measured orders
    4.00-4.01 (square), 3.98-4.01 (harmonic)."""
    model = ImpactFreeModel(MeshExcitation(stiffness=stiffness, friction=False))
    p = DimensionlessParameters(load=5.0, omega=1.2, damping=0.5, error=0.12)

    def run(n, samples=64):
        tr = simulate(model, p, periods=4, transient=0, x0=(6.0, 0.0),
                      integration=Integration(fixed_steps=n, samples_per_period=samples))
        assert tr.status is Status.OK
        return tr

    ref = run(6400, samples=1024)
    assert np.all(ref.contact == Contact.SURFACE) and np.all(ref.poincare_contact == Contact.SURFACE)
    assert ref.x.min() > p.backlash + 1.0   # measured 3.7: far from the kink
    errors = []
    for n in (50, 100, 200, 400):
        tr = run(n)
        assert np.all(tr.contact == Contact.SURFACE)
        errors.append(np.abs(tr.poincare - ref.poincare).max())
    errors = np.array(errors)
    order = np.log2(errors[:-1] / errors[1:])
    assert errors[-1] < 1e-8
    assert np.all((order >= 3.8) & (order <= 4.2)), order


@pytest.mark.parametrize("model", [IMPACT_FREE_SQUARE, ARGUED_IMPACT,
                                   dataclasses.replace(ISSUE12_IMPACT, boundary_law=BoundaryLaw.PAPER)],
                         ids=["impact-free", "impact", "impact-paper-rule"])
@pytest.mark.parametrize("params", [CASE1, CASE2, CASE3, CASE4], ids=["case1", "case2", "case3", "case4"])
def test_samples_lie_in_the_region_of_their_contact_mode(model, params):
    """Every state event is located on x = +-D: a sample (Hermite interpolant inside a
    step) never lies on the wrong side of the boundary of the mode it is logged with
    (an event located late would put samples of the old mode beyond D). Tolerance 1e-12."""
    tr = simulate(model, params, periods=40, transient=40,
                  integration=Integration(rtol=1e-10, samples_per_period=512, chatter_velocity=1e-6))
    assert tr.status is Status.OK
    x, c, d = tr.x, tr.contact, params.backlash
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(tr.v))
    assert np.all(x[c == Contact.SURFACE] >= d - 1e-12)
    assert np.all(x[c == Contact.BACK] <= -d + 1e-12)
    assert np.all(np.abs(x[c == Contact.DISENGAGED]) <= d + 1e-12)


@pytest.mark.parametrize("integration, tol", [
    (Integration(fixed_steps=15, samples_per_period=600), 2e-3),
    (Integration(rtol=1e-6, samples_per_period=600), 1e-4),
    (Integration(samples_per_period=600), 1e-8),
], ids=["rk4-15-steps", "rtol-1e-6", "default"])
def test_grazing_excursion_shorter_than_a_step_is_detected(integration, tol):
    """F = 0, xi = 0 from rest: while disengaged x = eps (1 - cos omega tau) (closed
    form), which with eps = (1 + 1e-3) / 2 exceeds D = 1 only for |omega tau - pi| <
    0.063, i.e. 2 % of the period, inside one step of 15 per period ([7/15, 8/15]) whose
    end points both lie inside the gap. The kernel must still see the crossing (probing
    the step's Hermite arc): the impact-free model enters tooth-surface contact there,
    the impact model logs one rebound at x = D at tau_1 = acos(1 - 1/eps) / omega with
    v_in = eps omega sin(omega tau_1) (the rebound law, measured on the defaults before
    issue 23, readings.ISSUE12). Measured impact time / velocity errors 8e-4 / 6e-4
    (15 steps), 9e-6 / 6e-6 (rtol 1e-6), 8e-10 / 5e-10 (default)."""
    eps, omega = (1 + 1e-3) / 2, 1.2
    p = DimensionlessParameters(load=0.0, omega=omega, damping=0.0, error=eps, restitution=ISSUE12_RESTITUTION)
    tau1 = math.acos(1 - 1 / eps) / omega
    v1 = eps * omega * math.sin(omega * tau1)
    free = simulate(IMPACT_FREE_SQUARE, p, periods=1, transient=0, integration=integration)
    assert free.status is Status.OK
    assert free.contact[300] == Contact.SURFACE            # phase 0.5, the top of the excursion
    assert free.x[300] == pytest.approx(2 * eps, abs=1e-5 + tol)
    changes = np.flatnonzero(np.diff(free.contact))
    assert len(changes) == 2 and np.all(np.abs(free.x[free.contact == Contact.DISENGAGED]) <= 1 + 1e-12)
    impact = simulate(dataclasses.replace(ISSUE12_IMPACT, excitation=SQUARE, switching=False), p, periods=1,
                      transient=0, integration=integration)
    assert impact.status is Status.OK
    assert list(impact.impacts["kind"]) == [SURFACE_KIND] and list(impact.impacts["outcome"]) == [K.REBOUND]
    assert impact.impacts["time"][0] == pytest.approx(tau1, abs=tol)
    assert impact.impacts["velocity"][0] == pytest.approx(v1, abs=tol)
    assert np.all(impact.contact == Contact.DISENGAGED) and np.all(np.abs(impact.x) <= 1 + 1e-12)


# --------------------------------------------------------------------------- impacts
def _call_boundary_impact(params, t, v, boundary, chatter_velocity=1e-9, model=None):
    """K._boundary_impact at time t with the model's contact stiffness and F_d there."""
    model = model or ARGUED_IMPACT
    pressing = params.load + params.error * params.omega**2 * math.cos(params.omega * t)
    k_c = contact_stiffness(model, (t % params.period) / params.period)
    return K._boundary_impact(float(v), float(boundary), k_c, pressing, model.kernel_arguments(params).numbers,
                              float(chatter_velocity))


def test_boundary_impact_map_is_exact():
    """_boundary_impact: rebound -e v, entry e v (== to the last bit), F_max =
    |v| sqrt(k_c 3 / (3 + 2 chi)) with k_c = kbar (h_e L_e + h_l L_l)."""
    p = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, restitution=0.555)
    model = ARGUED_IMPACT
    e = p.restitution
    excitation = p.load + p.error * p.omega**2          # at t = 0
    # fast approach at +D: F_max > F_d -> rebound, stays disengaged
    v = 1.2345678901234567
    v_new, mode, outcome, kind, f_max = _call_boundary_impact(p, 0.0, v, +1.0)
    assert (outcome, mode, kind) == (K.REBOUND, K.DISENGAGED, SURFACE_KIND)
    assert v_new == -e * v
    kbar, le, ll, he, hl = (float(f[0]) for f in pair_functions(model.excitation, np.array([0.0])))
    k_contact = kbar * (he * le + hl * ll)
    chi = model.hysteresis.factor(e)
    assert f_max == pytest.approx(v * math.sqrt(k_contact * 3 / (3 + 2 * chi)), rel=1e-13)
    assert f_max > excitation
    # slow approach at +D: F_max < F_d -> the teeth enter meshing
    v = 0.0123456789
    v_new, mode, outcome, kind, f_max = _call_boundary_impact(p, 0.0, v, +1.0)
    assert (outcome, mode, kind) == (K.ENTER, K.SURFACE, SURFACE_KIND)
    assert v_new == e * v
    assert f_max < excitation


def test_boundary_impact_back_rules():
    """At -D: the force law rebounds when F_max > -F_d, the paper's printed inequality
    when F_max < -F_d (docs/model.md 7.3, codes.BoundaryLaw); both with the parameters'
    restitution (boundary_restitution None, the defaults before issue 23, readings.ISSUE12)."""
    p = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, restitution=0.7)
    v = -0.8
    v_new, mode, outcome, kind, _ = _call_boundary_impact(p, 0.0, v, -1.0)
    assert (outcome, mode, kind) == (K.REBOUND, K.DISENGAGED, BACK_KIND) and v_new == -0.7 * v
    paper = dataclasses.replace(ISSUE12_IMPACT, boundary_law=BoundaryLaw.PAPER)
    v_new, mode, outcome, kind, _ = _call_boundary_impact(p, 0.0, v, -1.0, model=paper)
    assert (outcome, mode, kind) == (K.ENTER, K.BACK, BACK_KIND) and v_new == 0.7 * v


@pytest.mark.parametrize("v", [1.2345678901234567, 0.0123456789], ids=["fast", "slow"])
def test_boundary_laws_at_the_surface(v):
    """At +D, fast (F_max > F_d) and slow (F_max < F_d) approaches: the force law rebounds
    the fast one and lets the slow one in; the printed table (both rows x'+ = e x'-) and
    the absorbing law let both in with e v; the classical impact oscillator rebounds both
    with -e v; the boundary restitution replaces the parameters' e in every map."""
    p = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, restitution=0.555)
    fast = v > 1.0
    expected = {BoundaryLaw.FORCE: K.REBOUND if fast else K.ENTER, BoundaryLaw.PAPER: K.ENTER,
                BoundaryLaw.REBOUND: K.REBOUND, BoundaryLaw.ABSORB: K.ENTER}
    for law, outcome_expected in expected.items():
        for e in (None, 0.93):
            model = ImpactModel(boundary_law=law, boundary_restitution=e)
            v_new, mode, outcome, kind, f_max = _call_boundary_impact(p, 0.0, v, +1.0, model=model)
            factor = -(e or p.restitution) if outcome_expected == K.REBOUND else (e or p.restitution)
            assert (outcome, kind) == (outcome_expected, SURFACE_KIND), (law, e)
            assert mode == (K.DISENGAGED if outcome_expected == K.REBOUND else K.SURFACE)
            assert v_new == factor * v
            chi = model.hysteresis.factor(e or p.restitution)          # the boundary restitution's hysteresis
            assert f_max == pytest.approx(v * math.sqrt(contact_stiffness(model, 0.0) * 3 / (3 + 2 * chi)),
                                          rel=1e-13)


def test_boundary_impact_sticks_below_chatter_velocity():
    """A rebound whose outgoing speed e |v| is at most chatter_velocity ends in contact
    with v = 0; just above it, it still rebounds."""
    # Case 4 at omega tau = pi: F_d = 0.005 - 0.9 * 1.44 < 0, so every impact at +D rebounds
    t = math.pi / CASE4.omega
    e = CASE4.restitution
    v_new, mode, outcome, kind, _ = _call_boundary_impact(CASE4, t, 1e-10, +1.0, chatter_velocity=1e-9)
    assert (outcome, mode, kind, v_new) == (K.STICK, K.SURFACE, SURFACE_KIND, 0.0)
    cv = 1e-4
    v = 1.0001 * cv / e                     # just above the threshold: rebounds
    v_new, mode, outcome, _, _ = _call_boundary_impact(CASE4, t, v, +1.0, chatter_velocity=cv)
    assert (outcome, mode) == (K.REBOUND, K.DISENGAGED) and v_new == -e * v
    v = 0.9999 * cv / e                     # just below: sticks
    v_new, mode, outcome, _, _ = _call_boundary_impact(CASE4, t, v, +1.0, chatter_velocity=cv)
    assert (outcome, mode, v_new) == (K.STICK, K.SURFACE, 0.0)
    # a fast rebound at t = 0 with a large chatter velocity sticks too
    v_new, mode, outcome, _, _ = _call_boundary_impact(CASE1, 0.0, 2.0, +1.0, chatter_velocity=10.0)
    assert (outcome, mode, v_new) == (K.STICK, K.SURFACE, 0.0)


def _free_flight(p, t1, x1, v1):
    """Closed-form disengaged motion x'' = F + eps w^2 cos(w t) from (x1, v1) at t1."""
    f, w, eps = p.load, p.omega, p.error

    def x(t):
        s = t - t1
        return x1 + (v1 - eps * w * math.sin(w * t1)) * s + 0.5 * f * s * s - eps * (np.cos(w * t) - math.cos(w * t1))

    def v(t):
        return v1 + f * (t - t1) + eps * w * (np.sin(w * t) - math.sin(w * t1))

    return x, v


@pytest.mark.parametrize("params, min_flights", [(CASE2, 10), (CASE3, 20), (CASE4, 150)],
                         ids=["case2", "case3", "case4"])
def test_restitution_at_every_boundary_rebound(params, min_flights):
    """Impact model: every logged boundary impact has a boundary outcome and the
    approach velocity points into the boundary; after every rebound the closed-form free
    flight from (+-D, -e v_in) reaches the next logged boundary impact at x = +-D with the
    logged v_in, and stays inside the gap in between. Measured at rtol 1e-12: position
    1e-11, velocity 7e-12; tolerance 1e-8. A wrong restitution map
    (e.g. -v instead of -e v) misses by O(0.1). Measured on the defaults before issue 23
    (readings.ISSUE12: the rebound law, the parameters' restitution 0.55499) without damping
    in the backlash."""
    # undamped free flight (the closed form below): no damping in the backlash
    tr = simulate(dataclasses.replace(ISSUE12_IMPACT, damping_in_backlash=False), params, periods=50, transient=50,
                  integration=Integration(rtol=1e-12, atol=1e-14))
    assert tr.status is Status.OK
    imp = tr.impacts
    assert tr.counts["impacts_logged"] == tr.counts["impacts"]
    boundary = np.isin(imp["kind"], [SURFACE_KIND, BACK_KIND])
    assert set(imp["kind"][~boundary]) <= PULSE_KINDS
    assert set(imp["outcome"][~boundary]) <= {K.PULSE_IN_CONTACT, K.PULSE_DISENGAGED}
    assert set(imp["outcome"][boundary]) <= {K.REBOUND, K.ENTER, K.STICK}
    t, kind, v_in, outcome = (imp[k][boundary] for k in ("time", "kind", "velocity", "outcome"))
    assert np.all(np.diff(t) >= 0)
    assert np.all(v_in[kind == SURFACE_KIND] > 0) and np.all(v_in[kind == BACK_KIND] < 0)
    d, e = params.backlash, params.restitution
    flights = 0
    for i in np.flatnonzero(outcome[:-1] == K.REBOUND):
        x, v = _free_flight(params, t[i], d if kind[i] == SURFACE_KIND else -d, -e * v_in[i])
        target = d if kind[i + 1] == SURFACE_KIND else -d
        assert x(t[i + 1]) == pytest.approx(target, abs=1e-8)
        assert v(t[i + 1]) == pytest.approx(v_in[i + 1], abs=1e-8 * max(1.0, abs(v_in[i + 1])))
        inside = np.linspace(t[i], t[i + 1], 1001)[1:-1]
        assert np.all(np.abs(x(inside)) <= d + 1e-10)   # no boundary crossing was missed
        flights += 1
    assert flights >= min_flights   # measured 99 / 88 / 200 on ISSUE12 (13 / 41 / 197 on the reading it was written on)


# --------------------------------------------------------------------------- chatter
# The classical impact oscillator's law (always x' -> -e x') with a mean load pressing the
# teeth towards +D and an excitation that reverses the force for part of every period: the
# teeth leave the tooth surface, fly, and come back bouncing like a ball on a table, with
# rebound speeds falling by e, until the chatter ends in contact. These three cases chatter
# every period (measured 28 / 28 / 25 sticks in 30 periods, on the defaults before issue 23,
# readings.ISSUE12, without damping in the backlash: the boundary impacts take the parameters' e).
CHATTER = [DimensionlessParameters(load=0.1, omega=0.2, damping=0.5, error=3.0, restitution=0.7),
           DimensionlessParameters(load=0.1, omega=0.2, damping=0.5, error=6.0, restitution=0.7),
           DimensionlessParameters(load=0.1, omega=0.2, damping=0.1, error=3.0, restitution=0.7)]
REBOUND_LAW = dataclasses.replace(ISSUE12_IMPACT, boundary_law=BoundaryLaw.REBOUND, damping_in_backlash=False)


@pytest.mark.parametrize("params", CHATTER, ids=["eps3", "eps6", "xi0.1"])
def test_chattering_ends_in_contact(params):
    """With chatter_velocity 1e-6 every chatter ends: each stick closes a run of
    back-boundary rebounds in which (closed-form free flight from (-D, -e v_in)) every
    return lands on -D (abs 1e-8; measured 1e-9) with the logged next v_in (rel 1e-6;
    measured 2e-8), the speeds fall (ratio < 1), the stick happens at the first impact
    with e |v_in| <= chatter_velocity, and the run finishes far inside the step budget.
    Measured: 25-28 sticks, runs of at most 43-48 rebounds, 8,000-12,600 steps."""
    cv = 1e-6
    budget = 500_000
    tr = simulate(REBOUND_LAW, params, periods=30, transient=0,
                  integration=Integration(chatter_velocity=cv, max_steps=budget))
    assert tr.status is Status.OK
    assert tr.counts["chatter_sticks"] >= 3
    assert tr.counts["steps"] + tr.counts["rejected"] < budget / 10
    assert tr.counts["max_consecutive_boundary_impacts"] < 500
    assert tr.counts["impacts_logged"] == tr.counts["impacts"]
    imp = tr.impacts
    b = np.isin(imp["kind"], [SURFACE_KIND, BACK_KIND])
    t, kind, v_in, outcome = (imp[k][b] for k in ("time", "kind", "velocity", "outcome"))
    sticks = np.flatnonzero(outcome == K.STICK)
    assert len(sticks) == tr.counts["chatter_sticks"]
    d, e = params.backlash, params.restitution
    for s in sticks:
        assert kind[s] == SURFACE_KIND and e * abs(v_in[s]) <= cv
        j = s                                       # the chatter: the falling run of rebounds before the stick
        while j > 0 and outcome[j - 1] == K.REBOUND and kind[j - 1] == kind[s] and abs(v_in[j - 1]) > abs(v_in[j]):
            j -= 1
        assert s - j >= 10                          # a real chatter, not a single bounce
        assert np.all(e * np.abs(v_in[j:s]) > cv)   # every earlier one rebounded above the threshold
        # a ball bouncing under a slowly varying force returns as fast as it left: v_in(i+1) = e v_in(i)
        np.testing.assert_allclose(np.abs(v_in[s - 9:s + 1]) / (e * np.abs(v_in[s - 10:s])), 1.0, atol=0.02)
        for i in range(j, s):
            x, v = _free_flight(params, t[i], d, -e * v_in[i])
            assert x(t[i + 1]) == pytest.approx(d, abs=1e-8)
            assert v(t[i + 1]) == pytest.approx(v_in[i + 1], rel=1e-6)


def test_chattering_ends_with_default_chatter_velocity():
    """Same chatter with the default Integration (chatter_velocity 1e-9): below rebound
    speeds where the flight's apex v^2 / (2 |F_d|) is lost in the rounding of x = D the
    kernel's rounding floor ends the chatter (``_boundary_impact``). Measured 18 sticks in
    20 periods, 7,943 steps; without the floor the return speed locks at a few 1e-9 and the
    run exhausts any budget (measured before the floor: MAX_STEPS at 2e7 steps)."""
    tr = simulate(REBOUND_LAW, CHATTER[0], periods=20, transient=0, integration=Integration(max_steps=300_000))
    assert tr.status is Status.OK
    assert tr.counts["chatter_sticks"] >= 1
    assert tr.counts["max_consecutive_boundary_impacts"] < 1000


@pytest.mark.parametrize("integration", [Integration(max_steps=10), Integration(max_steps=10, fixed_steps=100),
                                         Integration(max_steps=2500)], ids=["adaptive", "fixed", "mid-run"])
def test_step_budget_returns_max_steps(integration):
    """A too small step budget ends the run with Status.MAX_STEPS (no exception, no hang);
    the unreached Poincare points stay NaN."""
    tr = simulate(ARGUED_IMPACT, CASE1, periods=20, transient=10, integration=integration)
    assert tr.status is Status.MAX_STEPS
    assert tr.counts["steps"] + tr.counts["rejected"] == integration.max_steps
    assert np.isnan(tr.poincare[-1]).all()
    reached = np.flatnonzero(np.isfinite(tr.poincare[:, 0]))
    assert np.array_equal(reached, np.arange(reached.size))   # a prefix of the periods


# --------------------------------------------------------------------------- models
@pytest.mark.parametrize("stiffness", [StiffnessModel.SQUARE, StiffnessModel.TVMS])
def test_impact_model_without_impacts_equals_impact_free_model_in_contact(stiffness):
    """Without friction (h_c = 1) and switching pulses, sum_c h_c L_c (kbar f + xi v) =
    kbar f + xi v since L_e + L_l = 1: in permanent contact (F = 5, xi = 0.5 from
    x0 = (6, 0)) both models obey the same ODE. Measured 5e-13; tolerance 1e-9. With the
    switching pulses on they differ by 4e-3 (the comparison is sensitive)."""
    ex = MeshExcitation(stiffness=stiffness, friction=False)
    p = DimensionlessParameters(load=5.0, omega=1.2, damping=0.5, error=0.12)
    kw = {"periods": 20, "transient": 20, "x0": (6.0, 0.0), "integration": Integration(rtol=1e-10, samples_per_period=256)}
    free = simulate(ImpactFreeModel(ex), p, **kw)
    impact = simulate(dataclasses.replace(ARGUED_IMPACT, excitation=ex, switching=False), p, **kw)
    for tr in (free, impact):
        assert tr.status is Status.OK
        assert np.all(tr.contact == Contact.SURFACE) and np.all(tr.poincare_contact == Contact.SURFACE)
    assert impact.counts["impacts"] == 0
    np.testing.assert_allclose(impact.poincare, free.poincare, rtol=0, atol=1e-9)
    np.testing.assert_allclose(impact.x, free.x, rtol=0, atol=1e-9)
    pulsed = simulate(dataclasses.replace(ARGUED_IMPACT, excitation=ex), p, **kw)
    assert np.abs(pulsed.poincare - free.poincare).max() > 1e-4


# --------------------------------------------------------------------------- inputs
@pytest.mark.parametrize("field, value", [
    ("damping", -0.1), ("omega", 0.0), ("omega", -1.0), ("load", math.nan), ("load", -1.0),
    ("error", math.inf), ("backlash", 0.0), ("restitution", 0.0), ("restitution", 1.5), ("damping", True),
])
def test_invalid_dimensionless_parameters(field, value):
    kwargs = {"load": 0.5, "omega": 1.2, "damping": 0.05, "error": 0.12}
    kwargs[field] = value
    with pytest.raises(InvalidParameter) as info:
        DimensionlessParameters(**kwargs)
    assert info.value.field == field


@pytest.mark.parametrize("kwargs, field", [
    ({"periods": 0}, "periods"), ({"transient": -1}, "transient"), ({"periods": 2.5}, "periods"),
    ({"x0": (math.nan, 0.0)}, "x0"), ({"x0": (0.0, math.inf)}, "x0"),
])
def test_invalid_simulate_arguments(kwargs, field):
    with pytest.raises(InvalidParameter) as info:
        simulate(IMPACT_FREE_SQUARE, CASE1, **kwargs)
    assert info.value.field == field


@pytest.mark.parametrize("kwargs, field", [
    ({"rtol": 0}, "rtol"), ({"rtol": -1e-9}, "rtol"), ({"atol": math.nan}, "atol"),
    ({"rtol": 1e308}, "rtol"), ({"rtol": 1e-300}, "rtol"),          # both were accepted
    ({"rtol": 0.99e-14}, "rtol"), ({"rtol": 1.01e-2}, "rtol"), ({"atol": 0.99e-16}, "atol"),
    ({"atol": 1.01e-2}, "atol"), ({"chatter_velocity": 1.0}, "chatter_velocity"),
    ({"chatter_velocity": 0.0}, "chatter_velocity"), ({"max_steps": 0}, "max_steps"),
    ({"fixed_steps": -1}, "fixed_steps"), ({"samples_per_period": 1.5}, "samples_per_period"),
])
def test_invalid_integration_settings(kwargs, field):
    with pytest.raises(InvalidParameter) as info:
        Integration(**kwargs)
    assert info.value.field == field


def test_tolerance_ends_are_accepted():
    """The command line passes atol = rtol / 100, so rtol's whole range is usable there;
    the counts' lower ends too (no samples and no impact log: a Poincare-only run)."""
    for rtol in (TOLERANCES["rtol"].low, TOLERANCES["rtol"].high):
        Integration(rtol=rtol, atol=rtol * 1e-2)
    Integration(max_steps=1, samples_per_period=0, log_capacity=0, fixed_steps=0)
    Integration(max_steps=10**10, samples_per_period=10**4, log_capacity=10**7, fixed_steps=10**6)


CORNERS = list(itertools.product(*[(RANGES[n].low, RANGES[n].high) for n in ("load", "omega", "damping", "error",
                                                                            "backlash", "restitution")]))


@pytest.mark.parametrize("model, lossless_may_exhaust", [
    (ARGUED_IMPACT, True), (ISSUE12_IMPACT, True), (PRE23_IMPACT_FREE, True), (ImpactModel(), False),
    (ImpactFreeModel(), False),
], ids=["impact (force law)", "impact (rebound law)", "impact-free", "impact (default)", "impact-free (default)"])
def test_every_corner_of_the_parameter_box_integrates(model, lossless_may_exhaust):
    """All 64 corners of load x omega x damping x error x backlash x restitution, three
    transient and three sampled periods, a budget of 500,000 steps: finite samples and
    forces, never diverged (omega 1e-6 did so at step 0). Measured on the force law
    (readings.ARGUED), the rebound law (the default before issue 23, readings.ISSUE12) and
    the impact-free model before issue 23 (h = 1, damping in the backlash), and on the
    defaults since issue 23. In the first three only a corner without any dissipation
    (xi = 0, e = 1) may exhaust the budget: at F = 100, D = 1e-3, omega 0.05 the teeth rattle elastically in
    the backlash (measured 2e7 impacts in 2e7 steps, 70 s, with the default budget); every
    other corner ends OK (at most 180,000 steps). Under the rebound law every corner with
    e = 1 at omega 0.05 and xi = 10 may too: lossless rebounds under damping shrink only as
    v_(n+1) = v_n (1 - 2 xi v_n / F) (no geometric accumulation for the chatter detection
    to end), so the teeth rattle against the boundary until the budget ends (measured: 5
    such corners, 5e5 impacts each). Under the defaults since issue 23 no corner may
    exhaust the budget: the boundary impacts take the boundary restitution 0.9 whatever
    the parameters' e, and the paper's law lets the teeth in at +D, so no rattle is
    lossless (measured: all 32 impact corners with e = 1 and all 64 impact-free corners end
    OK, at most 27,700 steps). Before the kernel shrank a step whose error estimate is NaN,
    the corner F 100, omega 0.05, xi 10, eps 0, D 1000 ended DIVERGED under both defaults (a
    step grown in the exact free flight, no damping in the backlash, overflowed on the stiff
    contact it entered)."""
    names = ("load", "omega", "damping", "error", "backlash", "restitution")
    for values in CORNERS:
        p = DimensionlessParameters(**dict(zip(names, values)))
        if isinstance(model, ImpactModel) and p.restitution < 1e-3:
            # at e = 1e-6 a switching impact would last 220-280 mesh periods (duration ~ 1 / e):
            # no isolated impact any more, which the model refuses to read as one
            with pytest.raises(InvalidParameter) as info:
                simulate(model, p, periods=3, transient=3)
            assert info.value.field == "restitution" and "mesh periods" in str(info.value)
            continue
        tr = simulate(model, p, periods=3, transient=3, integration=Integration(max_steps=500_000))
        lossless = p.restitution == 1 and (p.damping == 0 or model.boundary_law is BoundaryLaw.REBOUND
                                           if isinstance(model, ImpactModel) else p.damping == 0)
        lossless = lossless and lossless_may_exhaust
        assert tr.status is Status.OK or (lossless and tr.status is Status.MAX_STEPS), (values, tr.status)
        assert np.all(np.isfinite(tr.x)) and np.all(np.isfinite(tr.v)) and np.all(np.isfinite(tr.force)), values
